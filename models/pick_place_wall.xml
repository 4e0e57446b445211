<!-- pick-place-wall-v2: lift the puck over a wall and place it at a goal behind it (MT50 spec
     P3.5). Names read by task code follow Meta-World: obj, objjoint, objGeom, wall, goal. -->
<mujoco model="paco_pick_place_wall">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>

    <!-- the puck (objects/cylinder_puck.xml) -->
    <body name="obj" pos="0 0.6 0.02">
      <include file="objects/cylinder_puck.xml"/>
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
