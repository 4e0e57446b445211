<!-- the dial of dial-turn (MT50 spec P2.1), primitive geoms only: a knob (a disc with a grip bar
     across its top) on a vertical hinge. Included at the top level of a scene. The knob's geoms
     have contype 0 (conaffinity 1), as the genuine class: it touches the gripper, never the
     table it stands on. -->
<mujoco>
  <default>
    <default class="dial_solid">
      <geom group="4" contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.25 0.25 0.3 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the task moves this body to the sampled dial position D (z = 0, the table top) -->
    <body name="dial" pos="0 0.7 0">
      <site name="dialStart" pos="0 -0.05 0.035" size="0.005" group="3" rgba="0 0.8 0 1"/>
      <body name="dial_knob">
        <joint name="knob_Joint_1" type="hinge" axis="0 0 1" limited="true" range="-3.14 3.14"
               damping="1" armature="0.001"/>
        <!-- disc z 0..0.036, grip bar z 0.036..0.066 along local y -->
        <geom class="dial_solid" name="dial_disc" type="cylinder" pos="0 0 0.018"
              size="0.05 0.018"/>
        <geom class="dial_solid" name="dial_grip" type="box" pos="0 0 0.051"
              size="0.015 0.046 0.015"/>
        <!-- a visual pointer toward local -y -->
        <geom name="dial_pointer" type="box" pos="0 -0.038 0.062" size="0.004 0.008 0.005"
              group="1" contype="0" conaffinity="0" rgba="0.9 0.1 0.1 1"/>
      </body>
    </body>

    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.73 0.03" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
</mujoco>
