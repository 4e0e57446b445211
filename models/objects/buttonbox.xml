<!-- button-press-topdown objects: a box with a square hole and a spring button sliding down in it.
     authored for paco-mt10 from the facts in spec section 2.7 (primitive geoms only).
     body `box` is unrotated here; its geoms are written in world-aligned offsets from B. -->
<mujoco>
  <default>
    <!-- solid parts: collide with the gripper (contype/conaffinity 1), stiff contacts -->
    <default class="buttonbox_solid">
      <geom type="box" contype="1" conaffinity="1" condim="3" group="4"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the box at the task vector B; the hole of the square collar is x +-0.026, y +-0.024 -->
    <body name="box" pos="0 0.85 0.115">
      <!-- front and back walls (y = +-0.072), z from B.z - 0.114 to B.z + 0.09 -->
      <geom class="buttonbox_solid" pos="0 0.072 -0.012" size="0.12 0.048 0.102"/>
      <geom class="buttonbox_solid" pos="0 -0.072 -0.012" size="0.12 0.048 0.102"/>
      <!-- left and right walls between them (x = +-0.073) -->
      <geom class="buttonbox_solid" pos="0.073 0 -0.012" size="0.047 0.024 0.102"/>
      <geom class="buttonbox_solid" pos="-0.073 0 -0.012" size="0.047 0.024 0.102"/>
      <!-- points the task code reads: the unpressed cap and the hole (the target) -->
      <site name="buttonStart" pos="0 0 0.1935" size="0.005" rgba="0 0.8 0 1"/>
      <site name="hole" pos="0 0 0.1" size="0.005" rgba="0 0.8 0 1"/>

      <!-- the button: its frame is turned -1.57 about x like Meta-World's, so its body quaternion
           (observed) is the same; in this frame local -y is world up -->
      <body name="button" euler="-1.57 0 0">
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
        <!-- rod, collar and cap: vertical cylinders given by their world-z spans above the origin -->
        <geom class="buttonbox_solid" type="cylinder" size="0.021" fromto="0 -0.089 0 0 -0.167 0"
              rgba="0.2 0.2 0.2 1"/>
        <geom class="buttonbox_solid" type="cylinder" size="0.026" fromto="0 -0.158 0 0 -0.174 0"
              rgba="0.7 0.7 0.7 1"/>
        <geom name="btnGeom" class="buttonbox_solid" type="cylinder" size="0.043"
              fromto="0 -0.172 0 0 -0.194 0" rgba="0.7 0.05 0.05 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
