<!-- pick-place-v2: pick the puck up and carry it to a goal in the air (spec §2) -->
<mujoco model="paco_pick_place">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>

    <!-- the puck (objects/cylinder_puck.xml) -->
    <body name="obj" pos="0 0.6 0.02">
      <include file="objects/cylinder_puck.xml"/>
    </body>

    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.85 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
