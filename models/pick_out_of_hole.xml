<!-- pick-out-of-hole-v2: lift a small puck out of a 5.4 cm deep hole in a raised table top and
     carry it to a goal in the air (MT50 spec P3.6). Names read by task code follow Meta-World:
     obj, objjoint, objGeom, goal. -->
<mujoco model="paco_pick_out_of_hole">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>

    <!-- the raised top (z 0..0.054) in four slabs around the hole x -0.15..0.15,
         y 0.65..0.95, whose floor is the table top: stiff and strongly underdamped contact
         (solref 0.005 0.1, default solimp) as the genuine scene -->
    <body name="raised_table" pos="0 0.6 0">
      <geom name="raised_front" type="box" pos="0 -0.175 0.027" size="0.7 0.225 0.027"
            group="4" contype="0" conaffinity="1" condim="3" solref="0.005 0.1"
            material="paco_table"/>
      <geom name="raised_back" type="box" pos="0 0.375 0.027" size="0.15 0.025 0.027"
            group="4" contype="0" conaffinity="1" condim="3" solref="0.005 0.1"
            material="paco_table"/>
      <geom name="raised_left" type="box" pos="-0.425 0.225 0.027" size="0.275 0.175 0.027"
            group="4" contype="0" conaffinity="1" condim="3" solref="0.005 0.1"
            material="paco_table"/>
      <geom name="raised_right" type="box" pos="0.425 0.225 0.027" size="0.275 0.175 0.027"
            group="4" contype="0" conaffinity="1" condim="3" solref="0.005 0.1"
            material="paco_table"/>
    </body>

    <!-- the puck: 4 cm across and 4 cm tall, 10 g, an inertia so large it cannot turn. Its XML
         position lies inside the front slab, as the genuine scene: the hand hold expels it into
         the hole, then the reset places it -->
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.01" diaginertia="1e5 1e5 1e5"/>
      <geom name="objGeom" type="cylinder" size="0.02 0.02" group="0" contype="1"
            conaffinity="1" condim="4" friction="1 0.1 0.002" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.8 0.2 0.15 1"/>
    </body>

    <!-- goal marker (visual only) -->
    <site name="goal" pos="0 0.55 0.2" size="0.02" rgba="0.9 0.1 0.1 0.6"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
