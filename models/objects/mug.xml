<!-- the mug of coffee-button, coffee-pull and coffee-push (MT50 spec P1.9), primitive geoms
     only, included inside <worldbody> after the table and before the gripper: the genuine
     scene's body order (and so its joint order: the mug, the arm, then the machine's button) -->
<mujoco>
  <!-- the mug: a 5.6 cm wide, 6.6 cm tall body and a 4 cm disc handle on its +x side, 0.11 kg;
       its origin is its bottom centre. It starts 10 cm up at (0, 0.6), as Meta-World's, and
       falls during the hand hold, which leaves it yawed by about 1.4 deg and still rocking
       (spec P1.9); the tasks place its position and keep that orientation and velocity. Our
       free hand would knock the falling mug over on its way to hand_init, so the coffee tasks
       start it at hand_init (CoffeeTask::before_hold). The handle is turned by 1.57 rad (not
       pi/2), as Meta-World's, so that the compiled inertia is the genuine one to the last bit -->
  <body name="obj" pos="0 0.6 0.1">
    <freejoint/>
    <body name="mug">
      <geom name="mug_body" type="cylinder" size="0.028 0.033" pos="0 0 0.035" mass="0.1"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_handle" type="cylinder" size="0.02 0.005" pos="0.034 0 0.042"
            euler="1.57 0 0" mass="0.01" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.9 0.9 0.85 1"/>
      <!-- visual only, named `mug`: the observed orientation is this geom's frame, which sits
           3.05 cm up and turned +90 deg about z in the mug (the genuine mesh's principal-axis
           frame in MuJoCo 2.2.2, spec P1.9): upright it reads (0, 0, 0.7071, 0.7071) -->
      <geom name="mug" type="cylinder" size="0.029 0.032" pos="0 0 0.0305"
            quat="0.70710678 0 0 0.70710678" group="1" contype="0" conaffinity="0" mass="0"
            rgba="0.95 0.95 0.9 1"/>
      <site name="objSite" pos="0 0 0" size="0.004" group="3"/>
    </body>
  </body>

</mujoco>
