<!-- peg-insert-side objects: a 24 x 3 x 3 cm peg and a block with a 6 x 6 cm tunnel along x.
     authored for paco-mt10 from the facts in spec section 2.8 (primitive geoms only).
     the block body `box` is unrotated here; its geoms are world-aligned offsets from Q. -->
<mujoco>
  <default>
    <!-- block parts: static, stiff contacts -->
    <default class="peg_block_solid">
      <geom type="box" contype="1" conaffinity="1" condim="3" group="4"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.55 0.35 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the peg: explicit inertia so large that it practically cannot rotate -->
    <body name="peg" pos="0 0.6 0.03">
      <inertial mass="0.1" pos="0 0 0" diaginertia="1e5 1e5 1e5"/>
      <joint name="peg_free" type="free" limited="false" damping="0.005"/>
      <geom name="peg" type="box" size="0.12 0.015 0.015" contype="1" conaffinity="1" condim="3"
            group="1" rgba="0.3 1 0.3 1"/>
      <!-- the end that goes in, the far end, and the point the gripper aims at -->
      <site name="pegHead" pos="-0.1 0 0" size="0.004" rgba="0.9 0.2 0.1 1"/>
      <site name="pegEnd" pos="0.1 0 0" size="0.004" rgba="0.9 0.2 0.1 1"/>
      <site name="pegGrasp" pos="0.03 0 0.01" size="0.004" rgba="0.2 0.2 0.9 1"/>
    </body>

    <!-- the block at Q; tunnel cross-section y in +-0.03, z in [0.10, 0.16], open at x = +-0.096 -->
    <body name="box" pos="-0.3 0.6 0">
      <!-- below the tunnel -->
      <geom class="peg_block_solid" pos="0 0 0.05" size="0.096 0.09 0.05"/>
      <!-- the two sides of the tunnel -->
      <geom class="peg_block_solid" pos="0 0.06 0.13" size="0.096 0.03 0.03"/>
      <geom class="peg_block_solid" pos="0 -0.06 0.13" size="0.096 0.03 0.03"/>
      <!-- above the tunnel, and a slightly wider lid -->
      <geom class="peg_block_solid" pos="0 0 0.175" size="0.096 0.09 0.015"/>
      <geom class="peg_block_solid" pos="0 0 0.195" size="0.1 0.09 0.005"/>
      <!-- thin outer walls on both y sides -->
      <geom class="peg_block_solid" pos="0 0.095 0.1" size="0.1 0.005 0.1"/>
      <geom class="peg_block_solid" pos="0 -0.095 0.1" size="0.1 0.005 0.1"/>
      <!-- the entrance (facing +x) -->
      <site name="hole" pos="0.096 0 0.13" size="0.005" rgba="0 0.8 0 1"/>
      <!-- corners of the two reward prisms in front of the face, below and above the hole -->
      <site name="bottom_right_corner_collision_box_1" pos="0.11 0.1 0.01" size="0.0001"/>
      <site name="top_left_corner_collision_box_1" pos="0.15 -0.1 0.096" size="0.0001"/>
      <site name="bottom_right_corner_collision_box_2" pos="0.11 0.1 0.16" size="0.0001"/>
      <site name="top_left_corner_collision_box_2" pos="0.17 -0.1 0.19" size="0.0001"/>
    </body>
  </worldbody>
</mujoco>
