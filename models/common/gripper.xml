<!-- the gripper (spec §3): a free-floating hand welded to the mocap body, two slide fingers with
     pads and fingertip sites. Frames: the hand is rotated +90 deg about world y, so hand-local +x
     points down (world -z), local y is world y and local z is world x. Included in <worldbody>. -->
<mujoco>
  <!-- the named views of `render` (no effect on the physics), under the names Meta-World users
       know: "corner", the workspace seen from the robot's left rear corner, and "topview",
       straight down on the table (image top = far edge); "behindGripper" rides with the hand.
       They live here, with the gripper, so that a scene whose gripper is swapped for the
       genuine arm (test_env_hybrid_arm) gets the genuine file's cameras of the same names. -->
  <camera name="corner" mode="fixed" pos="-0.8 0.05 0.6" xyaxes="0.642 -0.767 0 0.342 0.286 0.895"/>
  <camera name="topview" mode="fixed" pos="0 0.6 1.6" xyaxes="1 0 0 0 1 0"/>

  <body name="mocap" mocap="true" pos="0 0 0">
    <geom name="mocap_marker" type="box" size="0.005 0.005 0.005" group="2" contype="0"
          conaffinity="0" rgba="0 0.5 1 0.3"/>
  </body>

  <!-- the centre of the arm's reach (tendons arm_reach*, gripper_control.xml): fitted so the
       hand stops short near the far edge of the workspace where the genuine arm's does -->
  <site name="armShoulder" pos="0 0 0.33" size="0.01" group="5"/>

  <body name="hand" pos="0 0.6 0.2" quat="0.70710678 0 0.70710678 0">
    <!-- calibrated against the genuine arm (measured 2026-12-12, MuJoCo 2.2.2):
         - mass: MuJoCo scales the weld's force by the hand subtree's inverse weight; 0.132 kg
           plus the two claws gives the genuine weld's 0.164 kg, so a stretched weld presses on
           buttons, doors and drawers as hard as the genuine arm (a 1 kg hand pressed 4x harder)
         - damping 40 stands in for the arm's joint damping: 3.2 cm lag at full speed (genuine
           3.4-3.6, a frictionless hand 2.8)
         - the arm's weight is the constant actuator `arm_weight` (gripper_control.xml), its
           reach the tendons `arm_reach*` there
         - rotational inertia 0.005: the arm keeps the hand upright against the sideways
           pushes of drawers and doors (0.00025 let a pushed drawer tilt it 5 cm off course) -->
    <joint name="hand_free" type="free" damping="40"/>
    <!-- behind and above the hand looking 45 deg down past the fingers (hand frame: x down,
         z = world x); "track": follows the hand's position, keeps its world orientation -->
    <camera name="behindGripper" mode="track" pos="-0.25 -0.25 0" xyaxes="0 0 1 -0.707 0.707 0"
            fovy="60"/>
    <inertial pos="-0.03 0 0" mass="0.132" diaginertia="0.005 0.005 0.005"/>
    <!-- gripper base: a block of the genuine gripper base's extents relative to the hand
         (measured on its collision hull, 2026-12-16): world x -0.038..0.024, y +-0.053,
         z 0.039..0.093 (5.4 cm tall, 10.6 wide). The spec's "6 x 8 x 11 cm" are the sizes
         MuJoCo reports for that mesh, its equivalent-inertia box, not its extents; the block
         we had from them (11 cm tall, 8 wide) met door, drawer and window handles where the
         genuine base does not -->
    <geom name="gripper_base" type="box" size="0.027 0.053 0.031" pos="-0.066 0 -0.007" group="4"
          contype="1" conaffinity="1" material="paco_metal"/>
    <!-- where the arm's weight acts (hand-local +x is world down) -->
    <site name="armWeight" pos="-0.03 0 0" size="0.002" group="5"/>
    <!-- the hand's end of the reach tendons -->
    <site name="armReach" pos="0 0 0" size="0.002" group="5"/>
    <site name="endEffector" pos="0.045 0 0" size="0.005" rgba="1 1 0 0.3" group="3"/>

    <!-- right finger: starts at hand y - 0.05, closes toward +y -->
    <body name="rightclaw" pos="0 -0.05 0">
      <joint name="r_close" type="slide" axis="0 1 0" limited="true" range="0 0.04"
             armature="100" damping="1000"/>
      <geom name="rightclaw_it" type="box" size="0.045 0.003 0.015" group="4" contype="1"
            conaffinity="1" condim="4" margin="0.001" solimp="0.8 0.9 0.01" solref="0.02 1"
            friction="1 0.005 0.0001" density="1000" material="paco_metal"/>
      <site name="rightEndEffector" pos="0.045 0 0" size="0.004" rgba="1 0 0 0.5" group="3"/>
      <!-- pad 3 mm inboard: the body origin is what the caging rewards read -->
      <body name="rightpad" pos="0 0.003 0">
        <geom name="rightpad_geom" type="box" size="0.045 0.003 0.015" group="1" contype="1"
              conaffinity="1" condim="4" margin="0.001" solimp="0.95 0.99 0.01" solref="0.01 1"
              friction="2 0.1 0.002" material="paco_pad"/>
      </body>
    </body>

    <!-- left finger: starts at hand y + 0.05, closes toward -y -->
    <body name="leftclaw" pos="0 0.05 0">
      <joint name="l_close" type="slide" axis="0 1 0" limited="true" range="-0.03 0"
             armature="100" damping="1000"/>
      <geom name="leftclaw_it" type="box" size="0.045 0.003 0.015" group="4" contype="1"
            conaffinity="1" condim="4" margin="0.001" solimp="0.8 0.9 0.01" solref="0.02 1"
            friction="1 0.005 0.0001" density="1000" material="paco_metal"/>
      <site name="leftEndEffector" pos="0.045 0 0" size="0.004" rgba="0 1 0 0.5" group="3"/>
      <body name="leftpad" pos="0 -0.003 0">
        <geom name="leftpad_geom" type="box" size="0.045 0.003 0.015" group="1" contype="1"
              conaffinity="1" condim="4" margin="0.001" solimp="0.95 0.99 0.01" solref="0.01 1"
              friction="2 0.1 0.002" material="paco_pad"/>
      </body>
    </body>
  </body>
</mujoco>
