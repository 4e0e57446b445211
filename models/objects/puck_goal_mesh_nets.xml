<!-- the shapes of the goal cage's nets (objects/puck_goal.xml) as convex meshes, for the
     plate-slide-side scene (plate-slide-side, plate-slide-back-side); included at the top level.
     Each mesh is the 8 corners of the same box as puck_goal_box_nets.xml's, in the net geom's own
     frame. MuJoCo meets a mesh with its general convex collider, one contact per pair, as it
     meets the genuine nets' convex meshes, where a box against the plate's box gives two to
     four; in plate-slide-side that parted the hands by 76 mm (docs/environment.md) -->
<mujoco>
  <asset>
    <mesh name="cage_back_net_hull"
          vertex="-0.103 -0.002 -0.084793  0.103 -0.002 -0.084793  -0.103 0.002 -0.084793
                  0.103 0.002 -0.084793  -0.103 -0.002 0.084793  0.103 -0.002 0.084793
                  -0.103 0.002 0.084793  0.103 0.002 0.084793"/>
    <mesh name="cage_side_net_hull"
          vertex="-0.002625 -0.07261 -0.08232  0.002625 -0.07261 -0.08232
                  -0.002625 0.07261 -0.08232  0.002625 0.07261 -0.08232
                  -0.002625 -0.07261 0.08232  0.002625 -0.07261 0.08232
                  -0.002625 0.07261 0.08232  0.002625 0.07261 0.08232"/>
    <mesh name="cage_roof_hull"
          vertex="-0.10306 -0.053655 -0.00267  0.10306 -0.053655 -0.00267
                  -0.10306 0.053655 -0.00267  0.10306 0.053655 -0.00267
                  -0.10306 -0.053655 0.00267  0.10306 -0.053655 0.00267
                  -0.10306 0.053655 0.00267  0.10306 0.053655 0.00267"/>
  </asset>
  <default>
    <default class="cage_back_net">
      <geom type="mesh" mesh="cage_back_net_hull"/>
    </default>
    <default class="cage_side_net">
      <geom type="mesh" mesh="cage_side_net_hull"/>
    </default>
    <default class="cage_roof">
      <geom type="mesh" mesh="cage_roof_hull"/>
    </default>
  </default>
</mujoco>
