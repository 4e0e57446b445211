<!-- door-open scene: a cabinet with a hinged door and a pull handle, authored from the spec's facts
     (metaworld_mt10_v2_spec.md §2.4). Names read by task code follow Meta-World: door, door_link,
     doorjoint, handle, goal. -->
<mujoco model="paco_door_open">
  <include file="common/physics.xml"/>

  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <!-- the cabinet, its hinged door and the handle (defaults and bodies) -->
  <include file="objects/door_cabinet.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
