<!-- dial-turn-v2: turn the dial's knob by a quarter turn or more (MT50 spec P2.1). Names read by
     task code follow Meta-World: dial, knob_Joint_1, goal. -->
<mujoco model="paco_dial">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <include file="objects/dial.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
