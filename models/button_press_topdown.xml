<!-- button-press-topdown-v2: press the button down into its box from above (spec §2.7) -->
<mujoco model="paco_button_press_topdown">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.8 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="objects/buttonbox.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
