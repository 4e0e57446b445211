<!-- shelf-place-v2: pick the block up and put it on the shelf's board (MT50 spec P4.8). Names
     read by task code follow Meta-World: obj, objjoint, objGeom, shelf, goal. -->
<mujoco model="paco_shelf_place">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the block, a 4 cm cube of 10 g with an inertia so large it practically cannot turn -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.01" diaginertia="1e5 1e5 1e5"/>
      <geom name="objGeom" type="box" size="0.02 0.02 0.02" group="0" contype="1"
            conaffinity="1" condim="4" friction="2 0.1 0.002" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.2 0.5 0.9 1"/>
    </body>
    <!-- the shelf, static; reset moves it -->
    <body name="shelf" pos="0 0.8 0">
      <include file="objects/shelf.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
