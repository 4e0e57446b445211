<!-- physics settings shared by every paco-mt10 scene (Meta-World V2 values, spec §1.1) -->
<mujoco>
  <compiler inertiagrouprange="4 5" inertiafromgeom="auto" angle="radian"/>
  <option timestep="0.0025" solver="Newton" iterations="50" tolerance="1e-10" jacobian="dense"
          cone="elliptic"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <asset>
    <texture name="paco_grid" type="2d" builtin="checker" rgb1="0.35 0.37 0.4" rgb2="0.3 0.32 0.35"
             width="256" height="256"/>
    <material name="paco_floor" texture="paco_grid" texrepeat="8 8"/>
    <material name="paco_table" rgba="0.55 0.42 0.3 1"/>
    <material name="paco_wall" rgba="0.5 0.38 0.27 1"/>
    <material name="paco_metal" rgba="0.6 0.6 0.65 1"/>
    <material name="paco_pad" rgba="0.15 0.15 0.15 1"/>
  </asset>
</mujoco>
