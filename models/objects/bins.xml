<!-- bin-picking's two static bins, authored for paco-mt10 from the MT50 spec P1.3: open boxes
     0.2 x 0.2 m outside, 0.18 x 0.18 inside, walls up to z 0.06, the floor's top at z 0.01.
     Bin A (`bin_start`) spans x -0.22..-0.02, bin B (`bin_goal`) x 0.02..0.22; neither moves.
     Contype 0 / conaffinity 1: they touch the gripper and the cube, never the table or each
     other. (One file with both: MuJoCo includes a file only once per scene.) Needs
     bin_classes.xml; included inside <worldbody>. -->
<mujoco>
  <body pos="-0.12 0.7 0" name="bin_start">
    <geom type="box" size="0.1 0.005 0.03" pos="0 0.095 0.03" class="bin_solid"/>
    <geom type="box" size="0.1 0.005 0.03" pos="0 -0.095 0.03" class="bin_solid"/>
    <geom type="box" size="0.005 0.09 0.03" pos="0.095 0 0.03" class="bin_solid"/>
    <geom type="box" size="0.005 0.09 0.03" pos="-0.095 0 0.03" class="bin_solid"/>
    <geom type="box" size="0.1 0.1 0.005" pos="0 0 0.005" class="bin_solid"/>
  </body>
  <body name="bin_goal" pos="0.12 0.7 0">
    <geom type="box" size="0.1 0.005 0.03" pos="0 0.095 0.03" class="bin_solid"/>
    <geom type="box" size="0.1 0.005 0.03" pos="0 -0.095 0.03" class="bin_solid"/>
    <geom type="box" size="0.005 0.09 0.03" pos="0.095 0 0.03" class="bin_solid"/>
    <geom type="box" size="0.005 0.09 0.03" pos="-0.095 0 0.03" class="bin_solid"/>
    <geom type="box" size="0.1 0.1 0.005" pos="0 0 0.005" class="bin_solid"/>
  </body>
</mujoco>
