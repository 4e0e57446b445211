<!-- the coffee machine of coffee-button, coffee-pull and coffee-push, authored for paco-mt10
     from the facts in the MT50 spec P1.8 (primitive geoms only; the mug is objects/mug.xml).
     The machine is static at M (the tasks move body `coffee_machine`); its button slides +y
     into it over 3 cm with no spring. Included inside <worldbody> after the gripper, as in
     Meta-World's scene; its collision geoms come in Meta-World's order and its cylinders are
     turned by 1.57 rad (not pi/2), so that contacts and inertias are the genuine ones to the
     last bit. -->
<mujoco>
  <!-- the machine at M (XML place (0, 0.9, 0)); geoms in the machine frame -->
  <body name="coffee_machine" pos="0 0.9 0">
    <body name="coffeemachine">
      <body name="cm_link">
        <!-- the button housing in front of the upper body, y -0.183..-0.083; the opening
             between its sides, top and bottom is x +-0.038, z 0.266-0.334 -->
        <geom type="box" size="0.031 0.05 0.035" pos="0.069 -0.133 0.3" class="cm_solid"/>
        <geom type="box" size="0.031 0.05 0.035" pos="-0.069 -0.133 0.3" class="cm_solid"/>
        <geom type="box" size="0.1 0.05 0.018" pos="0 -0.133 0.352" class="cm_solid"/>
        <geom type="box" size="0.1 0.05 0.018" pos="0 -0.133 0.248" class="cm_solid"/>
        <!-- the lower body, z 0-0.23, y +-0.098 -->
        <geom type="box" size="0.1 0.098 0.115" pos="0 0 0.115" class="cm_solid"/>
        <!-- the spout: a short pipe out of the front and a vertical nozzle, z 0.111-0.193 -->
        <geom type="cylinder" size="0.009 0.018" pos="0 -0.109 0.135" euler="1.57 0 0"
              class="cm_solid"/>
        <geom type="cylinder" size="0.016 0.041" pos="0 -0.141 0.152" class="cm_solid"/>
        <!-- the upper body, z 0.23-0.37 -->
        <geom type="box" size="0.1 0.098 0.07" pos="0 0 0.3" class="cm_solid"/>
        <!-- the mug's spot under the spout -->
        <site name="coffee_goal" pos="0 -0.22 0" size="0.01" rgba="0.2 0.8 0.2 0.6" group="3"/>
      </body>
      <!-- the button: a 6.4 cm disc, 6 cm deep, its front face at y -0.22 when out. Pushed in,
           it stays (no spring); past the 3 cm limit only MuJoCo's soft limit holds it, and its
           yield depends on its 0.1 kg and armature 0.001, kept as the spec gives them -->
      <body name="cmbutton">
        <joint name="goal_slidey" type="slide" axis="0 1 0" limited="true" range="0 0.03"
               damping="1" armature="0.001"/>
        <!-- its inertia from the geom (0.1 kg), as Meta-World's -->
        <geom name="cm_button" type="cylinder" size="0.032 0.03" pos="0 -0.19 0.3"
              euler="1.57 0 0" mass="0.1" class="cm_solid" rgba="0.8 0.1 0.1 1"/>
        <site name="buttonStart" pos="0 -0.22 0.3" size="0.005" rgba="0.2 0.8 0.2 0.8" group="3"/>
      </body>
    </body>
  </body>
  <!-- cosmetic marker of the mug goal (never read) -->
  <site name="mug_goal" pos="0 0.6 0.02" size="0.01" rgba="0.2 0.2 0.8 0.5" group="3"/>
</mujoco>
