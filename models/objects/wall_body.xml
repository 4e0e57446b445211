<!-- the inside of body `wall`: a 20 x 2 x 15 cm board standing on the table, centred in x and y on
     the body origin (MT50 spec P1.5, P1.7). Static: it touches the gripper and free objects
     (contype 0, conaffinity 1), never the table or other static parts. Included inside the
     scene's body `wall`, which sets the place. -->
<mujoco>
  <geom name="wall_board" type="box" size="0.1 0.01 0.075" pos="0 0 0.075" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.45 0.5 0.6 1"/>
</mujoco>
