<!-- button-press-topdown objects: a box with a square hole and a spring button sliding down in it.
     authored for paco-mt10 from the facts in spec section 2.7 (primitive geoms only).
     Frames as spec 2.7 gives them: body `box` is turned -1.57 rad about x (not exactly -pi/2, so
     its walls lean by 0.0008 rad), local y is world -z and local z world +y; the button's
     cylinders are turned back by +1.57, which leaves them exactly vertical. Those 0.8 mrad
     decide, in a few episodes in fifty, whether a closed finger resting on the hole's edge slips
     in: written with exact right angles, the box let the genuine arm's fingers slip where they
     hold on the genuine box (the hand 2 cm apart in 3 of 50 episodes); with the spec's frames the
     same arm stays within 3 mm in all 50 (run/results/env_2026-12-18b/). -->
<mujoco>
  <default>
    <!-- solid parts: collide with the gripper (contype/conaffinity 1), stiff contacts -->
    <default class="buttonbox_solid">
      <geom type="box" contype="1" conaffinity="1" condim="3" group="4"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the box at the task vector B; the hole of the square collar is x +-0.026, y +-0.024.
         Geom offsets below are box-local: (x, y, z) local = (x, -z, y) world -->
    <body name="box" pos="0 0.85 0.115" euler="-1.57 0 0">
      <!-- front and back walls (y = +-0.072), z from B.z - 0.114 to B.z + 0.09 -->
      <geom class="buttonbox_solid" pos="0 0.012 0.072" size="0.12 0.102 0.048"/>
      <geom class="buttonbox_solid" pos="0 0.012 -0.072" size="0.12 0.102 0.048"/>
      <!-- left and right walls between them (x = +-0.073) -->
      <geom class="buttonbox_solid" pos="0.073 0.012 0" size="0.047 0.102 0.024"/>
      <geom class="buttonbox_solid" pos="-0.073 0.012 0" size="0.047 0.102 0.024"/>
      <!-- points the task code reads: the unpressed cap and the hole (the target) -->
      <site name="buttonStart" pos="0 -0.1935 0" size="0.006" rgba="0.2 0.75 0.3 0.8" group="3"/>
      <site name="hole" pos="0 -0.1 0" size="0.006" rgba="0.2 0.75 0.3 0.8" group="3"/>

      <!-- the button: its frame is the box's (turned -1.57 about x like Meta-World's), so its
           body quaternion (observed) is the same; in this frame local -y is world up -->
      <body name="button">
        <inertial pos="0 -0.183 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
        <!-- slides along world z; the spring (springref above the range) holds it at the top
             limit. A press beyond -0.06 (success needs -0.073) goes through MuJoCo's default
             soft limit; what should stop it is the cap meeting the box top (q about -0.082):
             the box is static, so MuJoCo does not filter button-box contacts as parent-child
             ones (the genuine scene behaves the same way in MuJoCo 2.2.2, whatever spec s2.7
             says). Under the scripted expert's press q reaches -0.099 (genuine -0.091); it reached
             -0.164 while the hand weighed 1 kg, whose weld pressed 4x harder (common/gripper.xml) -->
        <joint name="btnbox_joint" type="slide" axis="0 -1 0" limited="true" range="-0.06 0"
               stiffness="0.5" springref="0.5" damping="1" armature="0.001"/>
        <!-- rod, collar and cap, by their world-z spans above the origin: 0.089-0.167,
             0.158-0.174, 0.172-0.194 (centre at local -y, half-length in size) -->
        <geom class="buttonbox_solid" type="cylinder" size="0.021 0.039" pos="0 -0.128 0" euler="1.57 0 0"
              rgba="0.2 0.2 0.2 1"/>
        <geom class="buttonbox_solid" type="cylinder" size="0.026 0.008" pos="0 -0.166 0" euler="1.57 0 0"
              rgba="0.7 0.7 0.7 1"/>
        <geom name="btnGeom" class="buttonbox_solid" type="cylinder" size="0.043 0.011"
              pos="0 -0.183 0" euler="1.57 0 0" rgba="0.7 0.05 0.05 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
