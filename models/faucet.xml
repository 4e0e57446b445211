<!-- faucet-open-v2 and faucet-close-v2: swing the faucet's lever to +x or -x (MT50 spec P2.7,
     P2.8). Names read by task code follow Meta-World: faucetBase, knob_Joint_1,
     handleStartOpen, handleStartClose. -->
<mujoco model="paco_faucet">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <include file="objects/faucet.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
