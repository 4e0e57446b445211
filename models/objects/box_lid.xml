<!-- box-close's open box and its lid, authored for paco-mt10 from the MT50 spec P1.4 (primitive
     geoms only). The box (`boxbody`, static, moved to the goal by the task) has a bin's layout:
     0.2 x 0.2 m, walls up to z 0.06. The lid is free: a 23 cm plate with a skirt, two posts and
     a grip bar, turned +90 deg about z so the bar runs along world x and the fingers (closing
     along y) grip across it. Two collision parts stand in for the genuine lid's two meshes,
     which collide (no class: default contacts, massless) as their convex hulls: a slab filling
     the skirt's cavity (so the lid rests on the wall tops, top_link at z ~0.0756, and cannot
     drop over them, as in Meta-World) and a plate filling the U between the posts and the bar.
     Needs bin_classes.xml and the box_lid class; included inside <worldbody>. -->
<mujoco>
  <body name="boxbody" pos="0 0.8 0">
    <body name="box">
      <geom type="box" size="0.1 0.005 0.03" pos="0 0.095 0.03" class="bin_solid"/>
      <geom type="box" size="0.1 0.005 0.03" pos="0 -0.095 0.03" class="bin_solid"/>
      <geom type="box" size="0.005 0.09 0.03" pos="0.095 0 0.03" class="bin_solid"/>
      <geom type="box" size="0.005 0.09 0.03" pos="-0.095 0 0.03" class="bin_solid"/>
      <geom type="box" size="0.1 0.1 0.005" pos="0 0 0.005" class="bin_solid"/>
    </body>
  </body>

  <body name="boxbodytop" pos="0 0.8 0" quat="1 0 0 1">
    <freejoint/>
    <body name="top_link" pos="0 0 0.075">
      <!-- plate, skirt, grip bar (along local y) and its two posts: 0.25 kg in all -->
      <geom type="box" size="0.115 0.115 0.003" pos="0 0 0.003" mass="0.02" class="box_lid"/>
      <geom type="box" size="0.005 0.115 0.008" pos="0.11 0 -0.008" mass="0.02" class="box_lid"/>
      <geom type="box" size="0.005 0.115 0.008" pos="-0.11 0 -0.008" mass="0.02"
            class="box_lid"/>
      <geom type="box" size="0.115 0.005 0.008" pos="0 0.11 -0.008" mass="0.02" class="box_lid"/>
      <geom type="box" size="0.115 0.005 0.008" pos="0 -0.11 -0.008" mass="0.02"
            class="box_lid"/>
      <geom type="capsule" size="0.008 0.05" pos="0 0 0.082" euler="1.5707963 0 0" mass="0.05"
            class="box_lid" rgba="0.3 0.3 0.35 1"/>
      <geom type="capsule" size="0.008 0.035" pos="0 0.05 0.043" mass="0.05" class="box_lid"
            rgba="0.3 0.3 0.35 1"/>
      <geom type="capsule" size="0.008 0.035" pos="0 -0.05 0.043" mass="0.05" class="box_lid"
            rgba="0.3 0.3 0.35 1"/>
      <!-- the genuine meshes' hulls as boxes: the slab z -0.0157..0.0058, the handle plate
           local x +-0.008, y +-0.058, z 0.004..0.089 (default contacts, group 0, no mass) -->
      <geom name="boxtop" type="box" size="0.1148 0.1148 0.01075" pos="0 0 -0.00495" mass="0"
            group="0" contype="1" conaffinity="1" condim="3" rgba="0.6 0.45 0.3 1"/>
      <geom name="BoxHandleGeom" type="box" size="0.008 0.058 0.0425" pos="0 0 0.0465"
            mass="0" group="0" contype="1" conaffinity="1" condim="3" rgba="0.3 0.3 0.35 1"/>
    </body>
  </body>
  <!-- a world marker, never moved or read -->
  <site name="goal" pos="0 0.7 0.05" size="0.01" rgba="0.9 0.1 0.1 0.5" group="3"/>
</mujoco>
