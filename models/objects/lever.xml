<!-- the lever of lever-pull (MT50 spec P3.4), frame-local (the scene includes this inside its
     body `lever`): a static column with a bearing on top and a 20 cm lever arm on a hinge about
     x at (0.12, 0, 0.25), a knob at its end. Positive angles turn the arm down; the task wants
     it up (q = -pi/2), outside the range [0, 1.57]. As the genuine scene, the 4 g link keeps
     MuJoCo's default limit softness so the hand can shove it through the lower limit (spec
     P3.0.3): a heavier link or a stiffer limit makes the task unsolvable. -->
<mujoco>
  <body name="lever_base">
    <geom name="lever_column" type="box" pos="0 0 0.125" size="0.041 0.083 0.125" group="4"
          contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
          rgba="0.35 0.35 0.4 1"/>
    <geom name="lever_bearing" type="cylinder" pos="0 0 0.25" size="0.083 0.041"
          zaxis="1 0 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.35 0.35 0.4 1"/>
    <geom name="lever_foot" type="box" pos="0 0 0.013" size="0.05 0.092 0.013" group="4"
          contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
          rgba="0.35 0.35 0.4 1"/>
  </body>
  <body pos="0.12 0 0.25" name="lever_link1">
    <joint name="LeverAxis" type="hinge" axis="1 0 0" limited="true" range="0 1.57"
           damping="2" armature="0.001"/>
    <!-- hub, axle, rod along the arm (-y) and the knob; 1 g each -->
    <geom name="lever_hub" type="cylinder" size="0.038 0.016" zaxis="1 0 0" mass="0.001"
          group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.75 0.2 0.2 1"/>
    <geom name="lever_axle" type="cylinder" pos="-0.025 0 0" size="0.016 0.046"
          zaxis="1 0 0" mass="0.001" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.75 0.2 0.2 1"/>
    <geom name="lever_rod" type="cylinder" pos="0 -0.091 0" size="0.012 0.1" zaxis="0 1 0"
          mass="0.001" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.75 0.2 0.2 1"/>
    <geom name="lever_knob" type="sphere" pos="0 -0.2 0" size="0.03" mass="0.001" group="4"
          contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
          rgba="0.75 0.2 0.2 1"/>
    <!-- objGeom (visual, massless): the genuine handle mesh's principal-axis frame in the link,
         (w, x, y, z) = (0.6625, 0.6625, -0.24717, 0.24717), which the observed quaternion
         reads; our primitive model carries it as this geom's orientation -->
    <geom name="objGeom" type="box" pos="0 -0.2 0" size="0.01 0.01 0.01"
          quat="0.6625 0.6625 -0.24717 0.24717" mass="0" group="1" contype="0"
          conaffinity="0" rgba="0.75 0.2 0.2 0.3"/>
    <site name="leverStart" pos="0 -0.2 0" size="0.005" group="3" rgba="0 0.8 0 1"/>
  </body>
</mujoco>
