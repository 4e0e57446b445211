<!-- window-open / window-close objects: a frame with one pane that slides along +x (with a handle
     bar 9.5 cm in front of it) beside one fixed pane.
     authored for paco-mt10 from the facts in spec section 2.9 (primitive geoms only). -->
<mujoco>
  <default>
    <!-- solid parts: stiff contacts -->
    <default class="window_solid">
      <geom type="box" contype="1" conaffinity="1" condim="3" group="4"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.36 0.26 0.27 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the frame at the task vector W -->
    <body name="window" pos="0 0.8 0.16">
      <!-- side posts, base plate, top and bottom rails -->
      <geom class="window_solid" pos="-0.216 0 0" size="0.015 0.03 0.181"/>
      <geom class="window_solid" pos="0.216 0 0" size="0.015 0.03 0.181"/>
      <geom class="window_solid" pos="0 0 -0.192" size="0.25 0.06 0.01"/>
      <geom class="window_solid" pos="0 0 -0.166" size="0.201 0.03 0.015"/>
      <geom class="window_solid" pos="0 0 0.166" size="0.201 0.03 0.015"/>

      <!-- the sliding pane: spans x in [W.x - 0.2, W.x] at q = 0, in front of the fixed pane -->
      <body name="windowb_a">
        <inertial pos="-0.1 -0.02 0" mass="0.638" diaginertia="0.005 0.006 0.002"/>
        <joint name="window_slide" type="slide" axis="1 0 0" limited="true" range="0 0.2"
               damping="2" armature="0.001"/>
        <!-- stiles (the one at the handle is wider), rails, glass and a thin middle bar -->
        <geom class="window_solid" pos="-0.014 -0.013 0" size="0.014 0.012 0.15"/>
        <geom class="window_solid" pos="-0.19 -0.013 0" size="0.01 0.012 0.15"/>
        <geom class="window_solid" pos="-0.104 -0.013 0.14" size="0.076 0.012 0.01"/>
        <geom class="window_solid" pos="-0.104 -0.013 -0.14" size="0.076 0.012 0.01"/>
        <geom class="window_solid" pos="-0.104 -0.018 0" size="0.076 0.001 0.13"
              rgba="0 0.3 0.4 0.2"/>
        <geom class="window_solid" pos="-0.104 -0.022 0" size="0.076 0.003 0.005"/>
        <!-- the handle: a vertical bar held by two standoffs (along y) ending in discs -->
        <geom class="window_solid" type="capsule" pos="-0.014 -0.095 0" size="0.008 0.045"
              rgba="0.65 0.65 0.65 1"/>
        <geom class="window_solid" type="capsule" size="0.008" rgba="0.65 0.65 0.65 1"
              fromto="-0.014 -0.025 0.045 -0.014 -0.095 0.045"/>
        <geom class="window_solid" type="capsule" size="0.008" rgba="0.65 0.65 0.65 1"
              fromto="-0.014 -0.025 -0.045 -0.014 -0.095 -0.045"/>
        <geom class="window_solid" type="cylinder" size="0.012" rgba="0.65 0.65 0.65 1"
              fromto="-0.014 -0.025 0.045 -0.014 -0.031 0.045"/>
        <geom class="window_solid" type="cylinder" size="0.012" rgba="0.65 0.65 0.65 1"
              fromto="-0.014 -0.025 -0.045 -0.014 -0.031 -0.045"/>
        <!-- the points the tasks observe: left of the bar (open) and right of it (close) -->
        <site name="handleOpenStart" pos="-0.04 -0.095 0" size="0.005" rgba="1 0 0 1"/>
        <site name="handleCloseStart" pos="0.01 -0.095 0" size="0.005" rgba="0 1 0 1"/>
      </body>

      <!-- the fixed pane: spans x in [W.x + 0.01, W.x + 0.19], behind the sliding one -->
      <body pos="0.1 0.013 0" name="windowb_b">
        <geom class="window_solid" pos="-0.09 0 0" size="0.01 0.012 0.15"/>
        <geom class="window_solid" pos="0.09 0 0" size="0.01 0.012 0.15"/>
        <geom class="window_solid" pos="0 0 0.14" size="0.08 0.012 0.01"/>
        <geom class="window_solid" pos="0 0 -0.14" size="0.08 0.012 0.01"/>
        <geom class="window_solid" pos="0 -0.005 0" size="0.08 0.001 0.13" rgba="0 0.3 0.4 0.2"/>
      </body>
    </body>
  </worldbody>
</mujoco>
