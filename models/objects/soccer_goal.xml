<!-- the soccer goal's colliders (MT50 spec P4.3), primitive boxes in the goal's frame (origin on
     the table, 6.4 cm inside the mouth): mouth x +-0.090, z 0..0.154, facing -y at y -0.064;
     a back panel leaning toward the mouth. Included inside the scene's body `soccer_goal`. -->
<mujoco>
  <!-- the side panels (their slanted back edges simplified to a straight one) -->
  <geom name="goal_side_right" type="box" size="0.00625 0.0511 0.0825"
        pos="0.09645 -0.0126 0.0825" group="4" contype="1" conaffinity="1" condim="3"
        solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.9 0.9 0.9 1"/>
  <geom name="goal_side_left" type="box" size="0.00625 0.0511 0.0825"
        pos="-0.09645 -0.0126 0.0825" group="4" contype="1" conaffinity="1" condim="3"
        solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.9 0.9 0.9 1"/>
  <!-- the back panel: its mid-line from (y 0.0562, z 0) to (y 0.0062, z 0.165) -->
  <geom name="goal_back" type="box" size="0.1027 0.007 0.0862" pos="0 0.0312 0.0825"
        euler="0.294 0 0" group="4" contype="1" conaffinity="1" condim="3"
        solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.9 0.9 0.9 1"/>
  <!-- the crossbar / roof -->
  <geom name="goal_roof" type="box" size="0.09045 0.0386 0.0057" pos="0.00025 -0.0251 0.1593"
        group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
        solref="0.01 1" rgba="0.9 0.9 0.9 1"/>
</mujoco>
