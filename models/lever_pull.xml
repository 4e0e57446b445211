<!-- lever-pull-v2: swing the lever up to vertical (MT50 spec P3.4). Names read by task code
     follow Meta-World: lever, lever_link1, LeverAxis, leverStart, objGeom, goal. -->
<mujoco model="paco_lever_pull">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the task moves this body to the sampled position L -->
    <body name="lever" pos="0 0.88 0">
      <include file="objects/lever.xml"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0.12 0.88 0.45" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
