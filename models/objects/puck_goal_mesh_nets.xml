<!-- the shapes of the goal cage's nets (objects/puck_goal.xml) as convex meshes, for the
     plate-slide-side scene (plate-slide-side, plate-slide-back-side); included at the top level.
     Vertices in the net geom's own frame, our own choice of a few corners fitted to the faces of
     the genuine collision hulls (measured on the compiled genuine scene, 2026-12-24; numbers
     below in the cage's frame). MuJoCo meets a mesh with its general convex collider, one
     contact per pair, as it meets the genuine nets' convex meshes, where a box against the
     plate's box gives two to four; in plate-slide-side that parted the hands by 76 mm
     (docs/environment.md) -->
<mujoco>
  <asset>
    <!-- the back net: the same inner face as the box (y 0.07614 at z 0.00941 up to 0.03532 at
         z 0.17401), ending at |x| 0.0979 where the side nets' inner faces meet it; the outer
         face 5.5 mm behind at the bottom (y 0.08167), 4.6 mm at the top; a ridge along the top
         at z 0.17755; the ends at |x| 0.10306 -->
    <mesh name="cage_back_net_hull"
          vertex="-0.0979 -0.002 -0.084793  -0.0979 -0.002 0.084793  -0.10306 0.003368 -0.086124
                  -0.10306 0.002632 0.082573  -0.10306 0.000978 0.087702
                  0.0979 -0.002 -0.084793  0.0979 -0.002 0.084793  0.10306 0.003368 -0.086124
                  0.10306 0.002632 0.082573  0.10306 0.000978 0.087702"/>
    <!-- the side nets: a wedge, not a box (as the genuine hulls): the inner face runs from the
         front edge at 0.09975 from the cage's axis to the back edge, 1.85 mm further in (0.0979),
         which follows the back net's inner face up (y 0.07614 at z 0.00941, 0.03688 at z
         0.17286); the outer face at 0.105 up to z 0.17274, its back edge along the back net's
         outer side; a ridge along the top at 0.10306 from the axis, z 0.1774 -->
    <mesh name="cage_side_net_left_hull"
          vertex="0.002625 -0.07261 -0.08232  0.002625 -0.07261 0.08232
                  0.004475 0.07334 -0.08232  0.004475 0.03408 0.08113
                  -0.002625 -0.07261 -0.08232  -0.002625 -0.07261 0.08101
                  -0.002625 0.07263 -0.08232  -0.002625 0.03137 0.08101
                  -0.000685 -0.07261 0.0857  -0.000685 0.03034 0.08566"/>
    <mesh name="cage_side_net_right_hull"
          vertex="-0.002625 -0.07261 -0.08232  -0.002625 -0.07261 0.08232
                  -0.004475 0.07334 -0.08232  -0.004475 0.03408 0.08113
                  0.002625 -0.07261 -0.08232  0.002625 -0.07261 0.08101
                  0.002625 0.07263 -0.08232  0.002625 0.03137 0.08101
                  0.000685 -0.07261 0.0857  0.000685 0.03034 0.08566"/>
    <!-- the roof: the same box as puck_goal_box_nets.xml's -->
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
    <default class="cage_side_net_left">
      <geom type="mesh" mesh="cage_side_net_left_hull"/>
    </default>
    <default class="cage_side_net_right">
      <geom type="mesh" mesh="cage_side_net_right_hull"/>
    </default>
    <default class="cage_roof">
      <geom type="mesh" mesh="cage_roof_hull"/>
    </default>
  </default>
</mujoco>
