<!-- the goal cage of the plate-slide family (MT50 spec P3.8), included inside the scene's body
     `puck_goal` (frame-local; the side variants turn that body 1.57 rad about z): a 20 cm wide
     cage open toward local -y, thin nets (boxes, or convex meshes: the scene's net
     classes), rails, posts and bars as capsules of radius 0.008. Stiff contact,
     contype/conaffinity 1 (the plate and the gripper touch it). -->
<mujoco>
  <body name="puck_goal_cage">
    <!-- Meta-World's order of the collision solids (back net, left net, roof, right net,
         rails, posts, bars: the contact order) and its 1.571 rad (not pi/2) turns of the
         capsules, so that where the plate or the gripper meets a capsule, the contact is the
         genuine one to the last bit -->
    <!-- the nets: boxes whose inner faces lie on the inner faces of the genuine collision
         hulls (measured on the compiled genuine scene, 2026-12-24): the back net's inner face
         runs from y 0.07614 at z 0.00941 up to y 0.03532 at z 0.17401 (0.2431 rad from
         vertical), the side nets' inner faces are at x = -0.09975 and +0.09975, the roof's
         underside at z 0.17403. Their shapes come from the scene's classes cage_back_net,
         cage_side_net_left, cage_side_net_right and cage_roof: boxes (puck_goal_box_nets.xml,
         the plate-slide scene) or convex meshes fitted closer to the genuine hulls
         (puck_goal_mesh_nets.xml, the plate-slide-side scene, which drives the plate into the
         nets: docs/environment.md) -->
    <geom name="cage_back_net" class="cage_back_net" pos="0 0.057671 0.092191"
          euler="0.24309 0 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <geom name="cage_side_net_left" class="cage_side_net_left" pos="-0.102375 0.0028 0.09173"
          group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <geom name="cage_roof" class="cage_roof" pos="0 -0.016155 0.1767"
          group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <geom name="cage_side_net_right" class="cage_side_net_right" pos="0.102375 0.0028 0.09173"
          group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <!-- bottom rails along y (y -0.069..0.077) -->
    <geom name="cage_rail_left" type="capsule" size="0.008 0.073" pos="-0.1 0.004 0.009"
          euler="1.571 0 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_rail_right" type="capsule" size="0.008 0.073" pos="0.1 0.004 0.009"
          euler="1.571 0 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <!-- front posts (z 0.009..0.173), the front top bar and the bottom back bar (along x) -->
    <geom name="cage_post_left" type="capsule" size="0.008 0.082" pos="-0.1 -0.0685 0.091"
          group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_post_right" type="capsule" size="0.008 0.082" pos="0.1 -0.0685 0.091"
          group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_top_bar" type="capsule" size="0.008 0.1" pos="0 -0.0685 0.174"
          euler="0 1.571 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_back_bar" type="capsule" size="0.008 0.1" pos="0 0.077 0.009"
          euler="0 1.571 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
  </body>
</mujoco>
