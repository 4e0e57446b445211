<!-- soccer-v2: shove the ball into a goal on the table (MT50 spec P4.3). Names read by task code
     follow Meta-World: soccer_ball, goal_whole. -->
<mujoco model="paco_soccer">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the ball: radius 2.6 cm, 40 g (a solid sphere's inertia) -->
    <body pos="0 0.6 0.03" name="soccer_ball">
      <joint name="soccer_ball_free" type="free" damping="0" armature="0"/>
      <body name="soccer_ball1">
        <inertial pos="0 0 0" mass="0.04" diaginertia="1.08e-5 1.08e-5 1.08e-5"/>
        <geom name="ball_geom" type="sphere" size="0.026" group="4" contype="1" conaffinity="1"
              condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.95 0.95 0.95 1"/>
      </body>
    </body>
    <!-- the goal, static; reset moves it to the target -->
    <body name="goal_whole" pos="0 0.9 0">
      <body name="soccer_goal">
        <include file="objects/soccer_goal.xml"/>
      </body>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.9 0" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
