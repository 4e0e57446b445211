<!-- assembly-v2 and disassemble-v2: put the wrench's ring over the peg, or lift it off
     (MT50 spec P1.1, P2.2). Names read by task code follow Meta-World: RoundNut (body and
     site), RoundNut-8, peg, pegTop. -->
<mujoco model="paco_assembly_peg">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <include file="objects/assembly_peg.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
