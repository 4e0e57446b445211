<!-- the wrench and peg of assembly and disassemble (MT50 spec P1.1, P2.2), primitive geoms only:
     a free wrench (an octagonal ring of eight capsules with a shank and a handle along its local
     -y) and a static peg the ring fits over. Included at the top level of a scene. -->
<mujoco>
  <default>
    <!-- the wrench's solids: group 4 with explicit masses, stiff contacts, touch everything -->
    <default class="wrench_solid">
      <geom group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.2 0.45 0.8 1"/>
    </default>
  </default>

  <worldbody>
    <!-- the wrench turned +90 deg about z (local -y is world +x); 0.22 kg -->
    <body pos="0.1 0.6 0.02" quat="1 0 0 1" name="RoundNut">
      <joint name="RoundNut_free" type="free" damping="0" armature="0"/>
      <site name="RoundNut" pos="0 0 0" size="0.005" group="3" rgba="0 0.8 0 1"/>
      <body name="asmbly_peg">
        <!-- the ring: eight capsules tangent to a circle of radius 0.048 -->
        <geom class="wrench_solid" name="ring_0" type="capsule" pos="0.048 0 0"
              size="0.019 0.015" zaxis="0 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_1" type="capsule" pos="0.036 0.036 0"
              size="0.019 0.015" zaxis="-1 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_2" type="capsule" pos="0 0.048 0"
              size="0.019 0.015" zaxis="1 0 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_3" type="capsule" pos="-0.036 0.036 0"
              size="0.019 0.015" zaxis="1 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_4" type="capsule" pos="-0.048 0 0"
              size="0.019 0.015" zaxis="0 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_5" type="capsule" pos="-0.036 -0.036 0"
              size="0.019 0.015" zaxis="-1 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_6" type="capsule" pos="0 -0.048 0"
              size="0.019 0.015" zaxis="1 0 0" mass="0.02"/>
        <geom class="wrench_solid" name="ring_7" type="capsule" pos="0.036 -0.036 0"
              size="0.019 0.015" zaxis="1 1 0" mass="0.02"/>
        <!-- shank and handle toward local -y -->
        <geom class="wrench_solid" name="wrench_shank" type="cylinder" pos="0 -0.1 0"
              size="0.012 0.05" zaxis="0 1 0" mass="0.02"/>
        <geom class="wrench_solid" name="wrench_handle" type="box" pos="0 -0.13 0"
              size="0.019 0.038 0.016" mass="0.04" rgba="0.8 0.3 0.2 1"/>
        <!-- the named visual handle and the handle's centre (observed) -->
        <geom name="WrenchHandle" type="box" pos="0 -0.13 0" size="0.019 0.038 0.016" group="1"
              contype="0" conaffinity="0" rgba="0.8 0.3 0.2 1"/>
        <site name="RoundNut-8" pos="0 -0.13 0" size="0.005" group="3" rgba="0.8 0 0 1"/>
      </body>
    </body>

    <!-- the peg: static; a group-1 cylinder that still collides (default contact), as the
         genuine one does -->
    <body name="peg" pos="0.1 0.8 0.05">
      <geom name="peg_cylinder" type="cylinder" size="0.02 0.05" group="1" contype="1"
            conaffinity="1" rgba="0.8 0.2 0.2 1"/>
      <site name="pegTop" pos="0 0 0.05" size="0.005" group="3" rgba="0 0 0.8 1"/>
    </body>
  </worldbody>
</mujoco>
