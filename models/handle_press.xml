<!-- handle-press-v2 and handle-pull-v2: the handle press facing the robot (grip toward -y), the
     handle pressed down (press) or lifted from its lowest point (pull) (MT50 spec P3.1, P3.3).
     Names read by task code follow Meta-World: box, handle_link, handleStart, handleRight,
     goalPress, goalPull. -->
<mujoco model="paco_handle_press">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the task moves this body to the sampled position B -->
    <body name="box" pos="0 0.88 0">
      <include file="objects/handle_press.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
