<!-- push-back-v2: drag a block from the far side of the table toward the robot (MT50 spec P3.7).
     Names read by task code follow Meta-World: obj, objjoint, objGeom, goal. -->
<mujoco model="paco_push_back">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the block: a 4 cm cube of 0.75 kg with a rough face (friction 2) and an inertia so large
         it does not turn -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="1e5 1e5 1e5"/>
      <geom name="objGeom" type="box" size="0.02 0.02 0.02" group="0" contype="1"
            conaffinity="1" condim="4" friction="2 0.1 0.002" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.2 0.5 0.9 1"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.6 0.02" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
