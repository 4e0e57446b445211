<!-- the goal cage of the plate-slide family (MT50 spec P3.8), included inside the scene's body
     `puck_goal` (frame-local; the side variants turn that body 1.57 rad about z): a 20 cm wide
     cage open toward local -y, thin nets as boxes, rails, posts and bars as capsules of radius
     0.008. Stiff contact, contype/conaffinity 1 (the plate and the gripper touch it). -->
<mujoco>
  <body name="puck_goal_cage">
    <!-- back net, slanted from y 0.079 at the bottom to y 0.0375 at the top -->
    <geom name="cage_back_net" type="box" pos="0 0.05825 0.09225" size="0.103 0.002 0.0858"
          euler="0.2443 0 0" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <!-- side nets at x = +-(0.098..0.105) -->
    <geom name="cage_side_net_right" type="box" pos="0.1015 0.004 0.093"
          size="0.0035 0.074 0.084" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <geom name="cage_side_net_left" type="box" pos="-0.1015 0.004 0.093"
          size="0.0035 0.074 0.084" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <!-- roof -->
    <geom name="cage_roof" type="box" pos="0 -0.01625 0.1765" size="0.103 0.05375 0.0025"
          group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
          solref="0.01 1" rgba="0.7 0.7 0.7 0.6"/>
    <!-- bottom rails along y -->
    <geom name="cage_rail_right" type="capsule" fromto="0.1 -0.069 0.009 0.1 0.077 0.009"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_rail_left" type="capsule" fromto="-0.1 -0.069 0.009 -0.1 0.077 0.009"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <!-- front posts, the front top bar and the bottom back bar -->
    <geom name="cage_post_right" type="capsule" fromto="0.1 -0.0685 0.009 0.1 -0.0685 0.173"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_post_left" type="capsule" fromto="-0.1 -0.0685 0.009 -0.1 -0.0685 0.173"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_top_bar" type="capsule" fromto="-0.1 -0.0685 0.174 0.1 -0.0685 0.174"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="cage_back_bar" type="capsule" fromto="-0.1 0.077 0.009 0.1 0.077 0.009"
          size="0.008" group="4" contype="1" conaffinity="1" condim="3"
          solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.5 0.5 0.5 1"/>
  </body>
</mujoco>
