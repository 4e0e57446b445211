<!-- the plug and its wall socket of peg-unplug-side (MT50 spec P4.2), primitive geoms. The plug
     (80 g, along x: a prong sphere, a flange disc, a knob sphere and a body box; sites pegHead
     and pegEnd) is free; the wall `box` is static, 5 cm thick, 20 x 20 cm, with a 4.4 x 4.4 cm
     socket through it at z 0.109..0.153. Reset puts the plug's prong into the socket: the
     sphere (radius 0.03) then overlaps the socket's faces by 8 mm, and the soft contacts hold
     it there as a press fit, as in V2. On purpose, as V2's model: the flange and the body box
     are turned by 1.57 rad about y, not by exactly pi/2, so the flange's back face leans 0.8
     mrad against the wall it touches (which of its rim points the contacts find, and so how
     the plug sits, depends on it); the geoms come in V2's order (the contacts' order), and the
     wall keeps V2's fifth box, inside its lower block but 1 mm past its +y side. Included
     inside <worldbody>. -->
<mujoco>
  <body name="plug1" pos="-0.252 0.6 0.131">
    <joint name="plug_free" type="free" damping="0" armature="0"/>
    <body name="plug">
      <geom name="plug_prong" type="sphere" size="0.03" pos="-0.035 0 0" mass="0.05" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.7 0.7 0.75 1"/>
      <geom name="plug_flange" type="cylinder" size="0.045 0.007" pos="-0.013 0 0"
            euler="0 1.57 0" mass="0.01" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.2 0.2 0.25 1"/>
      <geom name="plug_knob" type="sphere" size="0.04" pos="0.06 0 0" mass="0.01" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.2 0.2 0.25 1"/>
      <!-- half-sizes 0.035 along the plug's axis, 0.038 across it, once turned -->
      <geom name="plug_body" type="box" size="0.038 0.038 0.035" pos="0.025 0 0"
            euler="0 1.57 0" mass="0.01" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.2 0.2 0.25 1"/>
      <site name="pegHead" pos="-0.04 0 0" size="0.005" rgba="0.9 0.9 0.2 0"/>
      <site name="pegEnd" pos="0.04 0 0" size="0.005" rgba="0.9 0.9 0.2 0"/>
    </body>
  </body>
  <body name="box" pos="-0.3 0.6 0">
    <body name="plug_wall" pos="0 0 0.099">
      <geom name="wall_side1" type="box" size="0.025 0.039 0.022" pos="0 0.061 0.032"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.55 0.5 0.45 1"/>
      <geom name="wall_up" type="box" size="0.025 0.1 0.023" pos="0 0 0.077" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.55 0.5 0.45 1"/>
      <geom name="wall_low" type="box" size="0.025 0.1 0.055" pos="0 0 -0.045" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.55 0.5 0.45 1"/>
      <geom name="wall_inner" type="box" size="0.025 0.045 0.011" pos="0 0.056 -0.016"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.55 0.5 0.45 1"/>
      <geom name="wall_side2" type="box" size="0.025 0.039 0.022" pos="0 -0.061 0.032"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.55 0.5 0.45 1"/>
      <site name="hole" pos="0.02 0 0.03" size="0.005" rgba="0.9 0.9 0.2 0"/>
    </body>
  </body>
</mujoco>
