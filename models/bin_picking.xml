<!-- bin-picking-v2: carry a 4 cm cube from bin A (x -0.12) into bin B (x 0.12) (MT50 spec P1.3) -->
<mujoco model="paco_bin_picking">
  <include file="common/physics.xml"/>
  <include file="objects/bin_classes.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the cube: 4 cm, 0.1 kg; it starts 1 cm above bin A's floor and drops onto it during the
         hand reset (as in Meta-World, whose obj_height is read after that drop) -->
    <body name="obj" pos="-0.12 0.7 0.04">
      <freejoint/>
      <body name="objA">
        <geom name="objA_geom" type="box" size="0.02 0.02 0.02" mass="0.1" group="4" contype="1"
              conaffinity="1" condim="4" solimp="0.99 0.99 0.01" solref="0.01 1"
              rgba="0.2 0.5 0.85 1"/>
      </body>
    </body>
    <include file="objects/bins.xml"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
