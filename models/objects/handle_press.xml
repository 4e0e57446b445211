<!-- the handle press of handle-press, handle-press-side, handle-pull and handle-pull-side (MT50
     spec P2.10, P3.1), primitive geoms only: a static housing with a slot in its front (-y) face
     and a handle arm on a vertical slide that sticks out of the slot. Frames are box-local; the
     scene includes this inside its body `box` (the side variants turn that body 1.57 rad about
     z). Every geom has contype 0 and conaffinity 1, as the genuine class: the press touches the
     gripper only, never the table, and the handle never touches its housing. -->
<mujoco>
  <body name="hdlprs">
    <!-- the two side slabs (x 0.034..0.086 and -0.087..-0.035, y -0.11..0.11, z 0..0.2197).
         Their rounded front-top edge (radius 0.1247 about y 0.0146, z 0.095) is stepped with
         boxes inscribed in the arc: full depth to z 0.095, from y -0.095 to z 0.1545, from
         y -0.0546 to z 0.1987, from y 0.0146 to the top -->
    <geom name="hdlprs_right_low" type="box" pos="0.0603 0 0.0475" size="0.026 0.11 0.0475"
          group="4" contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_right_step1" type="box" pos="0.0603 0.0075 0.12475"
          size="0.026 0.1025 0.02975" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_right_step2" type="box" pos="0.0603 0.0277 0.17655"
          size="0.026 0.0823 0.02215" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_right_top" type="box" pos="0.0603 0.0623 0.20920"
          size="0.026 0.0477 0.0105" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_left_low" type="box" pos="-0.0607 0 0.0475" size="0.026 0.11 0.0475"
          group="4" contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_left_step1" type="box" pos="-0.0607 0.0075 0.12475"
          size="0.026 0.1025 0.02975" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_left_step2" type="box" pos="-0.0607 0.0277 0.17655"
          size="0.026 0.0823 0.02215" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_left_top" type="box" pos="-0.0607 0.0623 0.20920"
          size="0.026 0.0477 0.0105" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <!-- the middle block behind the slot (x -0.035..0.035, y -0.0546..0.11): to z 0.1987 at
         its front face, then the top from y 0.0146 -->
    <geom name="hdlprs_mid_low" type="box" pos="-0.00025 0.0277 0.09935"
          size="0.03495 0.0823 0.09935" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <geom name="hdlprs_mid_top" type="box" pos="-0.00025 0.0623 0.20920"
          size="0.03495 0.0477 0.0105" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
    <!-- the floor of the slot -->
    <geom name="hdlprs_foot" type="box" pos="0 -0.082 0.014" size="0.035 0.028 0.014"
          group="4" contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
  </body>

  <!-- the handle: an arm out of the slot toward -y with a grip bar across its end; pressed down
       is negative. Mass 2 g (1 g per geom), damping 30: it barely drifts under gravity -->
  <body pos="0 -0.05 0.15" name="handle_link">
    <joint name="handle_slide" type="slide" axis="0 0 1" limited="true" range="-0.1 0"
           damping="30" armature="0.001"/>
    <geom name="handle_arm" type="box" pos="0 -0.081 0" size="0.032 0.075 0.011" mass="0.001"
          group="4" contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.8 0.15 0.15 1"/>
    <geom name="handle_grip" type="cylinder" pos="0 -0.166 0" size="0.022 0.07"
          zaxis="1 0 0" mass="0.001" group="4" contype="0" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.8 0.15 0.15 1"/>
    <!-- the top of the grip (observed), its right end and the arm's middle -->
    <site name="handleStart" pos="0 -0.166 0.022" size="0.005" group="3" rgba="0 0.8 0 1"/>
    <site name="handleRight" pos="0.05 -0.166 0.014" size="0.005" group="3" rgba="0 0 0.8 1"/>
    <site name="handleCenter" pos="0 -0.12 0" size="0.005" group="3" rgba="0.8 0.8 0 1"/>
  </body>

  <!-- targets: the grip top pressed down (press tasks) or at its start height (pull tasks) -->
  <site name="goalPress" pos="0 -0.216 0.075" size="0.01" group="3" rgba="0.8 0 0 1"/>
  <site name="goalPull" pos="0 -0.216 0.172" size="0.01" group="3" rgba="0 0.8 0.8 1"/>
</mujoco>
