<!-- the coffee machine and the mug of coffee-button, coffee-pull and coffee-push, authored for
     paco-mt10 from the facts in the MT50 spec P1.8-P1.9 (primitive geoms only). The machine is
     static at M (the tasks move body `coffee_machine`); its button slides +y into it over 3 cm
     with no spring. The mug is free; its origin is its bottom centre. Included inside
     <worldbody>, the mug first: as in Meta-World its free joint is the scene's first joint
     (the task code finds every joint by name, so nothing depends on that order). -->
<mujoco>
  <!-- the mug: a 5.6 cm wide, 6.6 cm tall body and a 4 cm disc handle on its +x side, 0.11 kg.
       Meta-World's file has it 10 cm up at (0, 0.6), from where it falls during the hand reset,
       clear of the genuine arm; our hand starts at (0, 0.6, 0.2) and its finger, on its way to
       the start at y 0.4, would knock the falling mug over (it then lies on its side in every
       episode). So it starts on the table here: upright, without the ~1.4 deg yaw the fall
       leaves in the genuine scene (spec P1.9), a difference in the first observed quaternion
       only (tasks place the mug's position and keep its orientation) -->
  <body name="obj" pos="0 0.6 0">
    <freejoint/>
    <body name="mug">
      <geom name="mug_body" type="cylinder" size="0.028 0.033" pos="0 0 0.035" mass="0.1"
            group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.9 0.9 0.85 1"/>
      <geom name="mug_handle" type="cylinder" size="0.02 0.005" pos="0.034 0 0.042"
            euler="1.5707963 0 0" mass="0.01" group="4" contype="1" conaffinity="1" condim="3"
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

  <!-- the machine at M (XML place (0, 0.9, 0)); geoms in the machine frame -->
  <body name="coffee_machine" pos="0 0.9 0">
    <body name="coffeemachine">
      <body name="cm_link">
        <!-- lower and upper body: z 0-0.23 and 0.23-0.37, y +-0.098 -->
        <geom type="box" size="0.1 0.098 0.115" pos="0 0 0.115" class="cm_solid"/>
        <geom type="box" size="0.1 0.098 0.07" pos="0 0 0.3" class="cm_solid"/>
        <!-- the button housing in front of the upper body, y -0.183..-0.083; the opening
             between its sides, top and bottom is x +-0.038, z 0.266-0.334 -->
        <geom type="box" size="0.031 0.05 0.035" pos="0.069 -0.133 0.3" class="cm_solid"/>
        <geom type="box" size="0.031 0.05 0.035" pos="-0.069 -0.133 0.3" class="cm_solid"/>
        <geom type="box" size="0.1 0.05 0.018" pos="0 -0.133 0.352" class="cm_solid"/>
        <geom type="box" size="0.1 0.05 0.018" pos="0 -0.133 0.248" class="cm_solid"/>
        <!-- the spout: a short pipe out of the front and a vertical nozzle, z 0.111-0.193 -->
        <geom type="cylinder" size="0.009 0.018" pos="0 -0.109 0.135" euler="1.5707963 0 0"
              class="cm_solid"/>
        <geom type="cylinder" size="0.016 0.041" pos="0 -0.141 0.152" class="cm_solid"/>
        <!-- the mug's spot under the spout -->
        <site name="coffee_goal" pos="0 -0.22 0" size="0.01" rgba="0.2 0.8 0.2 0.6" group="3"/>
      </body>
      <!-- the button: a 6.4 cm disc, 6 cm deep, its front face at y -0.22 when out. Pushed in,
           it stays (no spring); past the 3 cm limit only MuJoCo's soft limit holds it, and its
           yield depends on its 0.1 kg and armature 0.001, kept as the spec gives them -->
      <body name="cmbutton">
        <joint name="goal_slidey" type="slide" axis="0 1 0" limited="true" range="0 0.03"
               damping="1" armature="0.001"/>
        <inertial pos="0 -0.19 0.3" mass="0.1" diaginertia="5.56e-5 5.56e-5 5.12e-5"/>
        <geom name="cm_button" type="cylinder" size="0.032 0.03" pos="0 -0.19 0.3"
              euler="1.5707963 0 0" class="cm_solid" rgba="0.8 0.1 0.1 1"/>
        <site name="buttonStart" pos="0 -0.22 0.3" size="0.005" rgba="0.2 0.8 0.2 0.8" group="3"/>
      </body>
    </body>
  </body>
  <!-- cosmetic marker of the mug goal (never read) -->
  <site name="mug_goal" pos="0 0.6 0.02" size="0.01" rgba="0.2 0.2 0.8 0.5" group="3"/>
</mujoco>
