<!-- reach-wall-v2: move the fingertips to a goal behind a short wall; the puck is
     present but unused (MT50 spec P4.7).
     Names read by task code follow Meta-World: obj, objjoint, objGeom. -->
<mujoco model="paco_reach_wall">
  <include file="common/physics.xml"/>
  <!-- the wall (objects/wall.xml), the first body, as the scene has always had it -->
  <worldbody>
    <body name="wall" pos="0.1 0.75 0.06">
      <include file="objects/wall.xml"/>
    </body>
  </worldbody>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the puck, 0.75 kg (explicit inertial; the group-0 geom adds no mass) -->
    <body name="obj" pos="0 0.6 0.015">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="8.80012e-4 8.80012e-4 8.80012e-4"/>
      <geom name="objGeom" type="cylinder" size="0.03 0.015" group="0" contype="1" conaffinity="1"
            condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.8 0.2 0.15 1"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.85 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
