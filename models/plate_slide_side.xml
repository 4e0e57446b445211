<!-- plate-slide-side-v2 (MT50 spec P3.9; also part 4's plate-slide-back-side): the
     cage is turned 1.57 rad (not exactly pi/2, as the genuine scene) about z, open toward +x.
     Names read by task code follow Meta-World: puck_goal, goal_slidex, goal_slidey, puck,
     goal. -->
<mujoco model="paco_plate_slide_side">
  <include file="common/physics.xml"/>
  <include file="objects/puck_goal_mesh_nets.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/puck.xml"/>
    <!-- the task moves the cage to its sampled position -->
    <body name="puck_goal" pos="-0.3 0.6 0" euler="0 0 1.57">
      <include file="objects/puck_goal.xml"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="-0.3 0.6 0" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
