<!-- window-open-v2 and window-close-v2: slide the window pane by its handle (spec §2.9, §2.10) -->
<mujoco model="paco_window">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.8 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="objects/window_horiz.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
