<!-- coffee-button-v2, coffee-pull-v2 and coffee-push-v2: the coffee machine and the mug
     (MT50 spec P1.8-P1.10) -->
<mujoco model="paco_coffee">
  <include file="common/physics.xml"/>
  <default>
    <!-- the machine's solid parts: static, stiff contacts with the gripper and the mug -->
    <default class="cm_solid">
      <geom contype="1" conaffinity="1" condim="3" group="4" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.25 0.25 0.28 1"/>
    </default>
  </default>
  <!-- the table, the mug, the gripper, the machine: Meta-World's body order, so that the joints
       (mug, arm, button) and the contacts come in the genuine order -->
  <worldbody>
    <include file="common/table.xml"/>
    <include file="objects/mug.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/coffee_machine.xml"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
