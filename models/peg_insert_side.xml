<!-- peg-insert-side-v2: pick the peg up and push its head into the side hole of the block (spec §2.8) -->
<mujoco model="paco_peg_insert_side">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.8 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="objects/peg_block.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
