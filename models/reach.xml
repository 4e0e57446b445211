<!-- reach-v2: move the fingertips to a goal in the air; the puck is present but unused (spec §2) -->
<mujoco model="paco_reach">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>

    <!-- the puck: 4 cm across and 4 cm tall, 0.75 kg -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="8.80012e-4 8.80012e-4 8.80012e-4"/>
      <geom name="objGeom" type="cylinder" size="0.02 0.02" contype="1" conaffinity="1"
            condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.8 0.2 0.15 1"/>
    </body>

    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.85 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
