<!-- peg-unplug-side-v2: pull the plug out of its wall socket along +x (MT50 spec P4.2). Names
     read by task code follow Meta-World: plug1, box, pegEnd. -->
<mujoco model="paco_peg_unplug_side">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/plug.xml"/>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="-0.1 0.6 0.131" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
