<!-- the inside of body `box`: the walls around the square hole, the sites the task code reads and
     the spring button. Authored for paco-mt10 from the facts in the MT10 spec §2.7 and the MT50
     spec P1.5-P1.7 (primitive geoms only). Everything is in the box frame; the scene's body `box`
     sets the pose: turned -1.57 rad about x for the topdown tasks (local y is world -z, local z
     world +y), unturned for button-press and button-press-wall (the button slides along -y).
     Included inside that body; needs buttonbox_classes.xml. -->
<mujoco>
  <!-- front and back walls (local z = +-0.072), local y from -0.09 to +0.114 -->
  <geom class="buttonbox_solid" pos="0 0.012 0.072" size="0.12 0.102 0.048"/>
  <geom class="buttonbox_solid" pos="0 0.012 -0.072" size="0.12 0.102 0.048"/>
  <!-- left and right walls between them (x = +-0.073) -->
  <geom class="buttonbox_solid" pos="0.073 0.012 0" size="0.047 0.102 0.024"/>
  <geom class="buttonbox_solid" pos="-0.073 0.012 0" size="0.047 0.102 0.024"/>
  <!-- points the task code reads: the unpressed cap and the hole (the target) -->
  <site name="buttonStart" pos="0 -0.1935 0" size="0.006" rgba="0.2 0.75 0.3 0.8" group="3"/>
  <site name="hole" pos="0 -0.1 0" size="0.006" rgba="0.2 0.75 0.3 0.8" group="3"/>

  <!-- the button: its frame is the box's, so its body quaternion (observed) is the box's; in
       this frame local -y points out of the box (world up for the topdown tasks) -->
  <body name="button">
    <inertial pos="0 -0.183 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
    <!-- slides along local -y; the spring (springref above the range) holds it at the outer
         limit. A press beyond -0.06 (success needs -0.073, -0.063 with the wall task's looser
         threshold) goes through MuJoCo's default soft limit, on purpose as in Meta-World V2;
         what should stop it is the cap meeting the box face (q about -0.082): the box is
         static, so MuJoCo does not filter button-box contacts as parent-child ones (the
         genuine scene behaves the same way in MuJoCo 2.2.2, MT50 spec P1.0.1). The yield
         depends on the button's mass and armature (0.01 kg, 0.001), kept as the spec gives
         them. Under the topdown expert's press q reaches -0.099 (genuine -0.091); it reached
         -0.164 while the hand weighed 1 kg, whose weld pressed 4x harder (common/gripper.xml) -->
    <joint name="btnbox_joint" type="slide" axis="0 -1 0" limited="true" range="-0.06 0"
           stiffness="0.5" springref="0.5" damping="1" armature="0.001"/>
    <!-- rod, collar and cap, by their spans along local -y: 0.089-0.167, 0.158-0.174,
         0.172-0.194 (centre at local -y, half-length in size) -->
    <geom class="buttonbox_solid" type="cylinder" size="0.021 0.039" pos="0 -0.128 0" euler="1.57 0 0"
          rgba="0.2 0.2 0.2 1"/>
    <geom class="buttonbox_solid" type="cylinder" size="0.026 0.008" pos="0 -0.166 0" euler="1.57 0 0"
          rgba="0.7 0.7 0.7 1"/>
    <geom name="btnGeom" class="buttonbox_solid" type="cylinder" size="0.043 0.011"
          pos="0 -0.183 0" euler="1.57 0 0" rgba="0.7 0.05 0.05 1"/>
  </body>
</mujoco>
