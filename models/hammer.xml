<!-- hammer-v2: pick up the hammer and drive the nail into the block (MT50 spec P2.9). Names read
     by task code follow Meta-World: hammerbody, box, nail_link, NailSlideJoint, goal. -->
<mujoco model="paco_hammer">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <include file="objects/hammer.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
