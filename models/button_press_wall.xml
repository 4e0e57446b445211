<!-- button-press-wall-v2: the unturned button box behind a wall across the hand's straight path
     (MT50 spec P1.7) -->
<mujoco model="paco_button_press_wall">
  <include file="common/physics.xml"/>
  <include file="objects/buttonbox_classes.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <body name="box" pos="0 0.9 0.12">
      <include file="objects/buttonbox_body.xml"/>
    </body>
    <!-- fixed wall x 0..0.2, y 0.59..0.61, z 0..0.15, taller than the button centre -->
    <body name="wall" pos="0.1 0.6 0">
      <include file="objects/wall_body.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
