<!-- push-wall-v2: slide the puck round the end of a short wall to a goal behind
     it (MT50 spec P4.6).
     Names read by task code follow Meta-World: obj, objjoint, objGeom. -->
<mujoco model="paco_push_wall">
  <include file="common/physics.xml"/>
  <!-- the wall (objects/wall.xml), the first body, as the scene has always had it -->
  <worldbody>
    <body name="wall" pos="0.1 0.75 0.06">
      <include file="objects/wall.xml"/>
    </body>
  </worldbody>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the puck (objects/cylinder_puck.xml) -->
    <body name="obj" pos="0 0.6 0.02">
      <include file="objects/cylinder_puck.xml"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.85 0.02" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
