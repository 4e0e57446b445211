<!-- drawer scene (drawer-open and drawer-close): a static case and a sliding drawer with a bar
     handle, authored from the spec's facts (metaworld_mt10_v2_spec.md §2.5). Names read by task
     code follow Meta-World: drawer, drawer_link, goal_slidey, goal. -->
<mujoco model="paco_drawer">
  <include file="common/physics.xml"/>

  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <!-- the drawer case and the sliding drawer (defaults and bodies) -->
  <include file="objects/drawer_cabinet.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
