<!-- the plate of the plate-slide tasks (MT50 spec P4.1): a 10 x 10 x 3 cm box of 50 g on two
     slide joints (x -0.2..0.2, y 0..0.3 from its channel), its bottom face on the table, so it
     can neither rise nor turn. Included inside <worldbody>; the scene's channel body
     `puck_channel` sits at (0, 0.6, 0.015). -->
<mujoco>
  <body name="puck_channel" pos="0 0.6 0.015">
    <body name="puck_link">
      <joint name="goal_slidex" type="slide" axis="1 0 0" range="-0.2 0.2" limited="true"
             damping="1" armature="0.001"/>
      <joint name="goal_slidey" type="slide" axis="0 1 0" range="0 0.3" limited="true"
             damping="1" armature="0.001"/>
      <geom name="puck" type="box" size="0.05 0.05 0.015" mass="0.05" group="4" contype="1"
            conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.85 0.85 0.9 1"/>
    </body>
  </body>
</mujoco>
