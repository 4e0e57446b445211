<!-- button-press-v2: push the button of an unturned button box along +y (MT50 spec P1.6) -->
<mujoco model="paco_button_press">
  <include file="common/physics.xml"/>
  <include file="objects/buttonbox_classes.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the box unturned: the button faces the robot and moves +y into the box; with B.z 0.115
         the block's base sits 5 mm inside the table (static, harmless, as in Meta-World) -->
    <body name="box" pos="0 0.9 0.12">
      <include file="objects/buttonbox_body.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
