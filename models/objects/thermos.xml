<!-- the thermos of stick-push / stick-pull (MT50 spec P4.4), primitive geoms: a static frame
     `object` on the table and the thermos on two slide joints (x, y: +-0.2): base, body, trim and
     cap cylinders and a handle loop on its -y side (opening y -0.130..-0.060, z 0.074..0.190,
     2 cm thick in x) with site `insertion` at the loop's centre. Its mass is V2's, measured on
     the genuine model (3.3303 kg from density 1000 on its colliders, whose trim and cap are
     meshes holding 0.104 kg less than our two cylinders; the whole inertial below, to the last
     digit: with our cylinders' 3.434 kg a pushed thermos answered the stick and the hand
     differently, and the hands parted by up to 4 cm). Included inside <worldbody>. -->
<mujoco>
  <body name="object" pos="0.2 0.6 0">
    <body name="thermos">
      <inertial mass="3.3303276162461071" pos="0 -0.0019673740851630047 0.14598043279327186"
                quat="0.99999802389632175 -0.0019880149525500716 0 0"
                diaginertia="0.030143500408152404 0.029386514840594777 0.0063482915945223374"/>
      <joint name="obj_slidex" type="slide" axis="1 0 0" range="-0.2 0.2" limited="true"
             damping="1" armature="0.001"/>
      <joint name="obj_slidey" type="slide" axis="0 1 0" range="-0.2 0.2" limited="true"
             damping="1" armature="0.001"/>
      <geom name="therm_base" type="cylinder" size="0.062 0.02" pos="0 0 0.02" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.3 0.3 0.35 1"/>
      <geom name="therm_body" type="cylinder" size="0.06 0.1" pos="0 0 0.14" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.6 0.2 0.2 1"/>
      <geom name="therm_trim" type="cylinder" size="0.0515 0.002" pos="0 0 0.242" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.7 0.7 0.7 1"/>
      <geom name="therm_cap" type="cylinder" size="0.047 0.043" pos="0 0 0.287" group="4"
            contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
            rgba="0.3 0.3 0.35 1"/>
      <geom name="handle_bar" type="box" size="0.01 0.005 0.068" pos="0 -0.135 0.132"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
      <geom name="handle_arm_up" type="box" size="0.01 0.04 0.005" pos="0 -0.09 0.195"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
      <geom name="handle_arm_low" type="box" size="0.01 0.04 0.005" pos="0 -0.09 0.069"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.3 0.3 0.35 1"/>
      <site name="insertion" pos="0 -0.09 0.132" size="0.01" rgba="0.9 0.9 0.2 0"/>
    </body>
  </body>
</mujoco>
