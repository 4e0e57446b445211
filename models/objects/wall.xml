<!-- a wall 24 cm long, 2 cm thick and 12 cm tall, frame-local (the scene includes this inside
     its static body `wall`; MT50 spec P3.5, also part 4's push-wall). Two coincident boxes as
     the genuine scene: a visible one with MuJoCo's default contact and a stiff collision one
     with contype 0, so contacts with the wall are doubled, as there. -->
<mujoco>
  <geom name="wall_visual" type="box" size="0.12 0.01 0.06" group="0" contype="1"
        conaffinity="1" condim="3" rgba="0.55 0.4 0.3 1"/>
  <geom name="wall_col" type="box" size="0.12 0.01 0.06" group="4" contype="0"
        conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0 0 0 0"/>
</mujoco>
