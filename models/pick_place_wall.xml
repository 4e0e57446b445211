<!-- pick-place-wall-v2: lift the puck over a wall and place it at a goal behind it (MT50 spec
     P3.5). Names read by task code follow Meta-World: obj, objjoint, objGeom, wall, goal. -->
<mujoco model="paco_pick_place_wall">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>

    <!-- the puck of pick-place: 4 cm across and 4 cm tall, 0.75 kg -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="8.80012e-4 8.80012e-4 8.80012e-4"/>
      <geom name="objGeom" type="cylinder" size="0.02 0.02" group="0" contype="1"
            conaffinity="1" condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.8 0.2 0.15 1"/>
    </body>

    <!-- the wall across the way, x -0.02..0.22, y 0.74..0.76 -->
    <body name="wall" pos="0.1 0.75 0.06">
      <include file="objects/wall.xml"/>
    </body>

    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.85 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
