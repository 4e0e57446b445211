<!-- stick-push-v2 / stick-pull-v2: a stick to put through the thermos's handle loop, then push
     or drag the thermos with it (MT50 spec P4.4, P4.5). Names read by task code follow
     Meta-World: stick, stick_end, object, obj_slidex, obj_slidey, insertion. -->
<mujoco model="paco_stick_obj">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/stick.xml"/>
    <include file="objects/thermos.xml"/>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0.4 0.6 0.132" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
