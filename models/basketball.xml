<!-- basketball-v2: pick the ball up and bring it over the hoop (MT50 spec P1.2), authored for
     paco-mt10 from the spec's facts (primitive geoms only). As in Meta-World the ball is the
     scene's first body with a joint (its free joint is joint 0), before the gripper. -->
<mujoco model="paco_basketball">
  <include file="common/physics.xml"/>
  <default>
    <!-- ball, backboard, pole and ring: stiff contacts, they touch the gripper and the ball -->
    <default class="bball_solid">
      <geom contype="1" conaffinity="1" condim="3" group="4" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.85 0.85 0.85 1"/>
    </default>
  </default>
  <worldbody>
    <!-- the ball: 6 cm across, 0.1 kg (solid-sphere inertia 3.6e-5) -->
    <body name="bsktball" pos="0 0.6 0.03">
      <freejoint/>
      <body name="basketball">
        <geom name="objGeom" type="sphere" size="0.03" mass="0.1" class="bball_solid"
              rgba="0.9 0.45 0.1 1"/>
      </body>
    </body>
    <include file="common/table.xml"/>
    <include file="common/gripper.xml"/>
    <!-- the basket at B (static; the task moves it): backboard x +-0.1, y +-0.01, z 0.22-0.36
         on a pole, and the ring 8.3 cm in front of it at z 0.25 -->
    <body name="basket_goal" pos="0 0.9 0">
      <body name="basketballhoop"/>
      <body name="backboardlink">
        <geom type="box" size="0.1 0.01 0.07" pos="0 0 0.29" class="bball_solid"/>
        <geom type="cylinder" size="0.007 0.108" pos="0 0 0.118" class="bball_solid"/>
        <geom type="cylinder" size="0.013 0.005" pos="0 0 0.005" class="bball_solid"/>
      </body>
      <body pos="0 -0.083 0.25" name="hooplink">
        <!-- the bracket to the backboard face -->
        <geom type="box" size="0.01 0.014 0.004" pos="0 0.06 0" class="bball_solid"/>
        <!-- the ring: 8 capsules tangent to a 4.4 cm circle, clear inside radius about 3.4 cm
             (the 3 cm ball passes with 4 mm to spare) -->
        <geom type="capsule" size="0.01 0.016" pos="0.044 0 -0.001" euler="1.5707963 0 0"
              class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="-0.044 0 -0.001" euler="1.5707963 0 0"
              class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="0 0.045 -0.001" euler="0 1.5707963 0"
              class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="0 -0.045 -0.001" euler="0 1.5707963 0"
              class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="0.031 0.032 -0.001"
              euler="1.5707963 0.7853982 0" class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="-0.031 -0.032 -0.001"
              euler="1.5707963 0.7853982 0" class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="0.031 -0.032 -0.001"
              euler="1.5707963 -0.7853982 0" class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <geom type="capsule" size="0.01 0.016" pos="-0.031 0.032 -0.001"
              euler="1.5707963 -0.7853982 0" class="bball_solid" rgba="0.9 0.2 0.1 1"/>
        <site name="goal" pos="0 0 0" size="0.01" rgba="0.2 0.8 0.2 0.6" group="3"/>
      </body>
    </body>
  </worldbody>
  <include file="common/gripper_control.xml"/>
</mujoco>
