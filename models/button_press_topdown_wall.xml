<!-- button-press-topdown-wall-v2: the topdown button box behind a low wall (MT50 spec P1.5).
     The box starts at the genuine file's place (0, 0.85, 0.12): the task reads the hole site
     before the first reset's layout is computed (a V2 quirk kept on purpose), so the first
     episode's target z is 0.22 and later ones 0.215, as in Meta-World. -->
<mujoco model="paco_button_press_topdown_wall">
  <include file="common/physics.xml"/>
  <include file="objects/buttonbox_classes.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the box turned -1.57 rad about x: local y is world -z, the button moves down -->
    <body name="box" pos="0 0.85 0.12" euler="-1.57 0 0">
      <include file="objects/buttonbox_body.xml"/>
    </body>
    <!-- fixed wall x 0..0.2, y 0.69..0.71, z 0..0.15 (not part of the task vector) -->
    <body name="wall" pos="0.1 0.7 0">
      <include file="objects/wall_body.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
