<!-- sweep-into-v2: push the block across the raised table top (z 0.05) over its square pocket
     (MT50 spec P4.9). Names read by task code follow Meta-World: obj, objjoint, objGeom. -->
<mujoco model="paco_sweep_into">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table_with_hole.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the block: 10 g, an inertia so large it practically cannot turn. V2's XML puts it inside
         the top slab and the first hand hold pushes it up to rest at z 0.0699; we start it on
         the surface instead (MT50 spec P4.13), and reset reads the resting z as V2 does -->
    <body name="obj" pos="0 0.6 0.07">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.01" diaginertia="1e5 1e5 1e5"/>
      <geom name="objGeom" type="box" size="0.02 0.02 0.02" group="0" contype="1"
            conaffinity="1" condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.2 0.5 0.9 1"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.84 0.02" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
