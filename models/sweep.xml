<!-- sweep-v2: sweep the block 0.4-0.6 m in +x to a goal near the table's right edge (MT50 spec
     P4.10). Names read by task code follow Meta-World: obj, objGeom. -->
<mujoco model="paco_sweep">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the block, a 4 cm cube of 0.1 kg; as in V2 its body origin is the centre of the cube's
         bottom face (the cube sits on a child at +2 cm), so a reset to z 0.02 drops it 2 cm -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <site name="obj" pos="0 0 0.02" size="0.005" rgba="0.9 0.9 0.2 0"/>
      <body pos="0 0 0">
        <geom name="objGeom" type="box" size="0.02 0.02 0.02" pos="0 0 0.02" group="4"
              contype="1" conaffinity="1" condim="4" mass="0.1" solimp="0.99 0.99 0.01"
              solref="0.01 1" rgba="0.2 0.5 0.9 1"/>
      </body>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0.5 0.65 0.01" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
