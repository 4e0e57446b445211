<!-- button-press-topdown objects: a box with a square hole and a spring button sliding down in it.
     authored for paco-mt10 from the facts in spec section 2.7 (primitive geoms only).
     Frames as spec 2.7 gives them: body `box` is turned -1.57 rad about x (not exactly -pi/2, so
     its walls lean by 0.0008 rad), local y is world -z and local z world +y; the button's
     cylinders are turned back by +1.57, which leaves them exactly vertical. Those 0.8 mrad
     decide, in a few episodes in fifty, whether a closed finger resting on the hole's edge slips
     in: written with exact right angles, the box let the genuine arm's fingers slip where they
     hold on the genuine box (the hand 2 cm apart in 3 of 50 episodes); with the spec's frames the
     same arm stays within 3 mm in all 50 (run/results/env_2026-12-18b/).
     The box's contents (walls, sites, button) are buttonbox_body.xml, shared with the unturned
     box of button-press and button-press-wall. -->
<mujoco>
  <include file="objects/buttonbox_classes.xml"/>

  <worldbody>
    <!-- the box at the task vector B; the hole of the square collar is x +-0.026, y +-0.024 -->
    <body name="box" pos="0 0.85 0.115" euler="-1.57 0 0">
      <include file="objects/buttonbox_body.xml"/>
    </body>
  </worldbody>
</mujoco>
