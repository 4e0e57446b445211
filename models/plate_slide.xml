<!-- plate-slide-v2 and plate-slide-back-v2 (MT50 spec P3.8, P3.10): slide the plate
     into the cage, or out of it toward the robot; the cage opens toward -y.
     Names read by task code follow Meta-World: puck_goal, goal_slidex, goal_slidey, puck,
     goal. -->
<mujoco model="paco_plate_slide">
  <include file="common/physics.xml"/>
  <include file="objects/puck_goal_box_nets.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/puck.xml"/>
    <!-- the task moves the cage to its sampled position -->
    <body name="puck_goal" pos="0 0.85 0">
      <include file="objects/puck_goal.xml"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.85 0" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
