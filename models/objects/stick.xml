<!-- the stick of stick-push / stick-pull (MT50 spec P4.4): a free 10 x 4 x 4 cm box along x,
     20 g, site `stick_end` at the centre of its +x end face. Included inside <worldbody>. -->
<mujoco>
  <body pos="-0.15 0.75 0.02" name="stick">
    <joint name="stick_free" type="free" damping="0" armature="0"/>
    <body name="stick_link">
      <geom name="stick_geom" type="box" size="0.05 0.02 0.02" mass="0.02" group="4"
            contype="1" conaffinity="1" condim="4" solimp="0.998 0.998 0.001" solref="0.02 1"
            rgba="0.45 0.3 0.2 1"/>
      <site name="stick_end" pos="0.05 0 0" size="0.005" rgba="0.9 0.9 0.2 0"/>
    </body>
  </body>
</mujoco>
