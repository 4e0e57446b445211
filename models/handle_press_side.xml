<!-- handle-press-side-v2 and handle-pull-side-v2 (MT50 spec P2.10, P3.2): press the handle
     down from above, or lift it from its lowest point; the press is turned 1.57 rad (not
     exactly pi/2, as the genuine scene) about z, so the handle points +x. Names read by task
     code follow Meta-World: box, handle_link, handleStart, handleCenter, goalPress, goalPull. -->
<mujoco model="paco_handle_press_side">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the task moves this body to the sampled position B -->
    <body name="box" pos="-0.3 0.7 0" euler="0 0 1.57">
      <include file="objects/handle_press.xml"/>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
