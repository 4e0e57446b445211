<!-- the plate of the plate-slide family (MT50 spec P3.8-P3.10, P4.1), included inside
     <worldbody>: a 10 x 10 x 3 cm plate of 50 g on two slides (x in [-0.2, 0.2], y in [0, 0.3]
     from (0, 0.6)), damping 1, armature 0.001. Its bottom is flush with the table top, as the
     genuine scene (no resting contact, so only the damping resists sliding). The limits keep
     MuJoCo's default softness on purpose: plate-slide-side succeeds only by pushing the light
     plate through its x limit (spec P3.0.3, P3.9). -->
<mujoco>
  <body name="puck_channel" pos="0 0.6 0.015">
    <body name="puck_link">
      <joint name="goal_slidex" type="slide" axis="1 0 0" limited="true" range="-0.2 0.2"
             damping="1" armature="0.001"/>
      <joint name="goal_slidey" type="slide" axis="0 1 0" limited="true" range="0 0.3"
             damping="1" armature="0.001"/>
      <inertial pos="0 0 0" mass="0.05" diaginertia="4.5e-5 4.5e-5 8.3e-5"/>
      <geom name="puck" type="box" size="0.05 0.05 0.015" group="4" contype="1"
            conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.25 0.45 0.8 1"/>
    </body>
  </body>
</mujoco>
