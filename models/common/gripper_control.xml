<!-- finger actuators and the mocap weld (spec §1.1); included at the top level of a scene -->
<mujoco>
  <actuator>
    <position name="r_close_act" joint="r_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
    <position name="l_close_act" joint="l_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
    <!-- the weight the genuine arm hangs on the hand: a constant 32.6 N down (gain 0, bias
         only) makes the hand sag 0.42 cm below the mocap at rest, as the genuine one does -->
    <general name="arm_weight" site="armWeight" gear="1 0 0 0 0 0" gainprm="0" biastype="affine"
             biasprm="32.6 0 0"/>
  </actuator>
  <!-- the genuine arm's reach (measured 2026-12-12): driven toward the far edge of the workspace
       its hand slows from about 12 cm before the edge (the arm nears full stretch) and stops
       short, at z = 0.08 near y = 0.83, yielding further only under a strong pull. Two limited
       tendons from armShoulder to the hand copy that: a soft stop at 0.83 m (default limit
       softness, so a stretched weld pushes past it as the genuine arm gives) and, 12 cm before
       it, a pure damper (solreflimit -0 -300: no spring, it only resists outward motion).
       Fitted on the experts' trajectories (`scripted` with its align flag): reach, push, pick-place and
       button from 5-8 cm to 2.3-4 cm worst deviation -->
  <tendon>
    <spatial name="arm_reach" limited="true" range="0 0.83">
      <site site="armShoulder"/>
      <site site="armReach"/>
    </spatial>
    <spatial name="arm_reach_damper" limited="true" range="0 0.71" solreflimit="-0 -300">
      <site site="armShoulder"/>
      <site site="armReach"/>
    </spatial>
  </tendon>
  <equality>
    <!-- the base env rewrites the weld data at load (anchor 0, relpos 0, identity, scale 1) -->
    <weld name="mocap_weld" body1="mocap" body2="hand" solref="0.02 1"
          relpose="0 0 0 1 0 0 0"/>
  </equality>
</mujoco>
