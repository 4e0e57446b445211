<!-- the short wall of pick-place-wall, push-wall and reach-wall (MT50 spec P3.5, P4.6, P4.7): a
     slab 24 cm long, 2 cm thick and 12 cm tall, frame-local (the scene includes this inside its
     static body `wall` at (0.1, 0.75, 0.06): x -0.02..0.22, y 0.74..0.76, z 0..0.12). Meta-World's
     wall has two coincident colliders (its nominally visual box collides too, with default contact
     parameters, beside the stiff collision box with contype 0): we keep both on purpose, so the
     puck and the fingers get the same two contacts. -->
<mujoco>
  <geom name="wall_visual" type="box" size="0.12 0.01 0.06" group="0" contype="1"
        conaffinity="1" condim="3" rgba="0.6 0.55 0.5 1"/>
  <geom name="wall_solid" type="box" size="0.12 0.01 0.06" group="4" contype="0"
        conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0 0 0 0"/>
</mujoco>
