<!-- table, retaining walls and floor (spec §1.2); included inside <worldbody> -->
<mujoco>
  <light name="paco_light" pos="0 0.6 2.5" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
  <geom name="floor" type="plane" pos="0 0 -0.913" size="3 3 0.1" material="paco_floor"
        contype="0" conaffinity="1"/>
  <body name="tablelink" pos="0 0.6 0">
    <!-- visual top 5.4 cm thick, its surface at z = 0 -->
    <geom name="tableTop_visual" type="box" size="0.7 0.4 0.027" pos="0 0 -0.027" group="1"
          material="paco_table" contype="0" conaffinity="0"/>
    <!-- collision block: top surface at z = 0, collides with anything of contype 1 -->
    <geom name="tableTop" type="box" size="0.7 0.4 0.46" pos="0 0 -0.46" group="4"
          contype="0" conaffinity="1" rgba="0 0 0 0"/>
  </body>
  <body name="table_walls" pos="0 0.6 0.06">
    <!-- four walls 12 cm high along the table edges -->
    <geom name="wall_near" type="box" size="0.7 0.01 0.06" pos="0 -0.39 0" contype="0"
          conaffinity="1" condim="3" material="paco_wall"/>
    <geom name="wall_far" type="box" size="0.7 0.01 0.06" pos="0 0.39 0" contype="0"
          conaffinity="1" condim="3" material="paco_wall"/>
    <geom name="wall_right" type="box" size="0.01 0.38 0.06" pos="0.69 0 0" contype="0"
          conaffinity="1" condim="3" material="paco_wall"/>
    <geom name="wall_left" type="box" size="0.01 0.38 0.06" pos="-0.69 0 0" contype="0"
          conaffinity="1" condim="3" material="paco_wall"/>
  </body>
</mujoco>
