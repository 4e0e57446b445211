<!-- the shapes of the goal cage's nets (objects/puck_goal.xml) as boxes, for the plate-slide
     scene (plate-slide, plate-slide-back); included at the top level. The half sizes: back net
     0.103 x 0.002 x 0.084793, side nets 0.002625 x 0.07261 x 0.08232, roof 0.10306 x 0.053655 x
     0.00267. The plate-slide-side scene takes convex meshes (puck_goal_mesh_nets.xml);
     here box-shaped meshes did not help (docs/environment.md) -->
<mujoco>
  <default>
    <default class="cage_back_net">
      <geom type="box" size="0.103 0.002 0.084793"/>
    </default>
    <default class="cage_side_net_left">
      <geom type="box" size="0.002625 0.07261 0.08232"/>
    </default>
    <default class="cage_side_net_right">
      <geom type="box" size="0.002625 0.07261 0.08232"/>
    </default>
    <default class="cage_roof">
      <geom type="box" size="0.10306 0.053655 0.00267"/>
    </default>
  </default>
</mujoco>
