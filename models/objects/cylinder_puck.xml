<!-- the puck of reach, push and pick-place (MT10 spec §2) and of their wall variants (MT50 spec
     P3.5, P4.6): a cylinder 4 cm across and 4 cm tall of 0.75 kg on a free joint, frame-local
     (the scene includes this inside its body `obj`, which sets the start). The explicit inertial
     carries the mass; names as Meta-World's: objjoint, objGeom. -->
<mujoco>
  <joint name="objjoint" type="free" damping="0" armature="0"/>
  <inertial pos="0 0 0" mass="0.75" diaginertia="8.80012e-4 8.80012e-4 8.80012e-4"/>
  <geom name="objGeom" type="cylinder" size="0.02 0.02" group="0" contype="1" conaffinity="1"
        condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.8 0.2 0.15 1"/>
</mujoco>
