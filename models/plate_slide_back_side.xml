<!-- plate-slide-back-side-v2: slide the plate in +x out of the cabinet to a goal on the table
     (MT50 spec P4.1). Names read by task code follow Meta-World: puck, puck_goal, goal_slidex,
     goal_slidey. -->
<mujoco model="paco_plate_slide_back_side">
  <include file="common/physics.xml"/>
  <worldbody>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <include file="objects/plate_slider.xml"/>
    <!-- the cabinet, static, turned 1.57 rad (as V2, not exactly pi/2) so its mouth faces +x;
         reset moves it to (-0.25, 0.6, 0) -->
    <body name="puck_goal" pos="-0.3 0.6 0" quat="0.70739 0 0 0.70683">
      <include file="objects/plate_cabinet.xml"/>
    </body>
    <!-- goal marker (cosmetic) -->
    <site name="goal" pos="0 0.6 0.015" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
