<!-- hammer-v2's objects (MT50 spec P2.9), primitive geoms only: a free hammer (a handle along
     its local x with a T-shaped head at x 0.16) and a block with a nail on a slide toward +y
     into it. Included at the top level of a scene. -->
<mujoco>
  <default>
    <!-- collision solids: group 4, stiff contacts, touch everything -->
    <default class="hammer_solid">
      <geom group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.45 0.3 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the hammer, 1.1 kg (explicit masses); the task places it from the task vector -->
    <body pos="0 0.6 0.02" name="hammerbody">
      <joint name="hammer_free" type="free" damping="0" armature="0"/>
      <body name="hammer">
        <!-- the geoms in Meta-World's order, turned by its 1.57 rad (not pi/2), so that the
             compiled inertia and the contact order are the genuine ones to the last bit -->
        <geom class="hammer_solid" name="HammerHandle" type="capsule" size="0.02 0.14"
              euler="0 1.57 0" mass="0.1"/>
        <geom class="hammer_solid" name="hammer_neck" type="cylinder" pos="0.16 0 0"
              size="0.026 0.025" euler="0 1.57 0" mass="0.2" rgba="0.5 0.5 0.55 1"/>
        <!-- the head across local y: thin inner discs and the two striking faces -->
        <geom class="hammer_solid" name="hammer_head_in1" type="cylinder" pos="0.16 0.026 0"
              size="0.02 0.015" euler="1.57 0 0" mass="0.1" rgba="0.5 0.5 0.55 1"/>
        <geom class="hammer_solid" name="hammer_face1" type="cylinder" pos="0.16 0.056 0"
              size="0.038 0.016" euler="1.57 0 0" mass="0.3" rgba="0.5 0.5 0.55 1"/>
        <geom class="hammer_solid" name="hammer_face2" type="cylinder" pos="0.16 -0.056 0"
              size="0.038 0.016" euler="1.57 0 0" mass="0.3" rgba="0.5 0.5 0.55 1"/>
        <geom class="hammer_solid" name="hammer_head_in2" type="cylinder" pos="0.16 -0.026 0"
              size="0.02 0.015" euler="1.57 0 0" mass="0.1" rgba="0.5 0.5 0.55 1"/>
      </body>
    </body>

    <!-- the block: 20 x 20 x 22 cm, front face at y 0.75, a slot x 0.224..0.256,
         z 0.096..0.124 through it along y -->
    <body name="box" pos="0.24 0.85 0">
      <body name="hammerblock">
        <!-- top, cheeks, bottom: Meta-World's order (the contact order) -->
        <geom class="hammer_solid" name="block_top" type="box" pos="0 0 0.172"
              size="0.1 0.1 0.048" rgba="0.6 0.45 0.3 1"/>
        <geom class="hammer_solid" name="block_cheek_right" type="box" pos="0.058 0 0.11"
              size="0.042 0.1 0.014" rgba="0.6 0.45 0.3 1"/>
        <geom class="hammer_solid" name="block_cheek_left" type="box" pos="-0.058 0 0.11"
              size="0.042 0.1 0.014" rgba="0.6 0.45 0.3 1"/>
        <geom class="hammer_solid" name="block_bottom" type="box" pos="0 0 0.048"
              size="0.1 0.1 0.048" rgba="0.6 0.45 0.3 1"/>
      </body>
      <!-- the nail in front of the slot; driven in is +y (at 0.1 its head meets the block) -->
      <body pos="0 -0.21 0.11" name="nail_link">
        <joint name="NailSlideJoint" type="slide" axis="0 1 0" limited="true" range="0 0.1"
               damping="2" armature="0.001"/>
        <!-- shaft, then head (Meta-World's order), turned by 1.57 rad -->
        <geom class="hammer_solid" name="nail_shaft" type="cylinder" pos="0 0.057 0"
              size="0.01 0.06" euler="1.57 0 0" rgba="0.7 0.7 0.75 1"/>
        <geom class="hammer_solid" name="nail_head" type="cylinder" size="0.03 0.009"
              euler="1.57 0 0" rgba="0.7 0.7 0.75 1"/>
      </body>
      <!-- the nail head's start (fixed to the box) and the goal -->
      <site name="nailHead" pos="0 -0.215 0.11" size="0.005" group="3" rgba="0 0.8 0 1"/>
      <site name="goal" pos="0 -0.11 0.11" size="0.01" group="3" rgba="0.8 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
