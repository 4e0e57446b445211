<!-- door-lock-v2 and door-unlock-v2: swing the door's lock arm down (lock) or back up (unlock)
     (MT50 spec P2.4, P2.5). Names read by task code follow Meta-World: door, door_link,
     lock_link, lockStartLock, lockStartUnlock, goal_lock, goal_unlock. -->
<mujoco model="paco_door_lock">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
  </worldbody>
  <include file="objects/door_lock.xml"/>
  <include file="common/gripper_control.xml"/>
</mujoco>
