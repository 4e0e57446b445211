<!-- box-close-v2: carry the lid onto the box (MT50 spec P1.4) -->
<mujoco model="paco_box_close">
  <include file="common/physics.xml"/>
  <include file="objects/bin_classes.xml"/>
  <default>
    <!-- the lid's own parts: stiff contacts, condim 4 -->
    <default class="box_lid">
      <geom contype="1" conaffinity="1" condim="4" group="4" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.6 0.45 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/box_lid.xml"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
