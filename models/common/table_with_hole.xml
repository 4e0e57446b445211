<!-- the table with a square hole (MT50 spec P2.6; also sweep-into's), included inside
     <worldbody> in place of table.xml: the top surface at z = 0.05, a hole x -0.08..0.08,
     y 0.76..0.92 down to a floor at z = 0, and no retaining walls -->
<mujoco>
  <light name="paco_light" pos="0 0.6 2.5" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
  <geom name="floor" type="plane" pos="0 0 -0.913" size="3 3 0.1" material="paco_floor"
        contype="0" conaffinity="1"/>
  <body name="tablelink" pos="0 0.6 0">
    <!-- the block under everything, its top at z = 0: the floor of the hole -->
    <geom name="tableBase" type="box" size="0.7 0.4 0.46" pos="0 0 -0.46" group="4"
          contype="0" conaffinity="1" material="paco_table"/>
    <!-- the raised top, z -0.05..0.05, in four slabs around the hole -->
    <geom name="tableTop_left" type="box" size="0.31 0.4 0.05" pos="-0.39 0 0" group="4"
          contype="0" conaffinity="1" material="paco_table"/>
    <geom name="tableTop_right" type="box" size="0.31 0.4 0.05" pos="0.39 0 0" group="4"
          contype="0" conaffinity="1" material="paco_table"/>
    <geom name="tableTop_near" type="box" size="0.08 0.28 0.05" pos="0 -0.12 0" group="4"
          contype="0" conaffinity="1" material="paco_table"/>
    <geom name="tableTop_far" type="box" size="0.08 0.04 0.05" pos="0 0.36 0" group="4"
          contype="0" conaffinity="1" material="paco_table"/>
  </body>
</mujoco>
