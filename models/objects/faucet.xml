<!-- the faucet of faucet-open and faucet-close (MT50 spec P2.7, P2.8), primitive geoms only:
     a static base and column, and a lever on a vertical hinge that points -y (toward the robot)
     at angle 0. Included at the top level of a scene. -->
<mujoco>
  <default>
    <!-- collision solids: group 4 (mass from density 1000), stiff contacts, touch everything -->
    <default class="faucet_solid">
      <geom type="cylinder" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.7 0.7 0.75 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the task moves this body to the sampled faucet position F (z = 0, on the table) -->
    <body name="faucetBase" pos="0 0.8 0">
      <body name="faucet_mount">
        <body name="faucet_link">
          <!-- foot disc and column, z 0 to 0.105 -->
          <geom class="faucet_solid" name="faucet_foot" pos="0 0 0.009" size="0.046 0.009"/>
          <geom class="faucet_solid" name="faucet_column" pos="0 0 0.061" size="0.017 0.044"/>
          <!-- the turning part: neck, lever and hub (the first two along local y) -->
          <body pos="0 0 0.124" name="faucet_link2">
            <joint name="knob_Joint_1" type="hinge" axis="0 0 1" limited="true"
                   range="-1.57 1.57" damping="2" armature="0.001"/>
            <!-- the neck, the lever and the hub, in Meta-World's order and with its 1.57 rad
                 (not pi/2) turn about x, so that the compiled inertia and the contact order
                 are the genuine ones to the last bit -->
            <geom class="faucet_solid" name="faucet_neck" pos="0 -0.05 0.001" size="0.012 0.021"
                  euler="1.57 0 0"/>
            <geom class="faucet_solid" name="faucet_lever" type="capsule" pos="0 -0.12 0.001"
                  size="0.017 0.055" euler="1.57 0 0" rgba="0.8 0.15 0.15 1"/>
            <geom class="faucet_solid" name="faucet_hub" pos="0 0 0.001" size="0.032 0.02"/>
            <!-- beside the lever's end on its -x side (open) and +x side (close) -->
            <site name="handleStartOpen" pos="-0.015 -0.175 0" size="0.005" group="3"
                  rgba="0 0.8 0 1"/>
            <site name="handleStartClose" pos="0.015 -0.175 0" size="0.005" group="3"
                  rgba="0.8 0 0 1"/>
          </body>
        </body>
      </body>
    </body>

    <!-- goal markers (cosmetic) -->
    <site name="goal_open" pos="0.175 0.8 0.125" size="0.02" rgba="0 0.8 0 0.5"/>
    <site name="goal_close" pos="-0.175 0.8 0.125" size="0.02" rgba="0.8 0 0 0.5"/>
  </worldbody>
</mujoco>
