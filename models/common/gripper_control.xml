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
  <equality>
    <!-- the base env rewrites the weld data at load (anchor 0, relpos 0, identity, scale 1) -->
    <weld name="mocap_weld" body1="mocap" body2="hand" solref="0.02 1"
          relpose="0 0 0 1 0 0 0"/>
  </equality>
</mujoco>
