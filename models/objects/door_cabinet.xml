<!-- the cabinet, its hinged door and the handle (spec §2.4): defaults and bodies,
     included at the top level of a scene -->
<mujocoinclude>
  <default>
    <!-- collision solids of cabinet and door: group 4 gives them mass (density 1000); stiff
         contacts (solimp 0.99 0.99 0.01, solref 0.01 1), the spec's puck settings (§2.1) -->
    <default class="door_solid">
      <geom type="box" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.35 0.37 0.4 1"/>
    </default>
    <!-- the handle's round parts, same contact settings -->
    <default class="door_handle_part">
      <geom type="cylinder" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.75 0.75 0.75 1"/>
    </default>
  </default>
  <worldbody>
    <!-- the task moves this body to the sampled door position D -->
    <body name="door" pos="0 0.9 0.15">
      <!-- cabinet shell, open toward -y (the robot) -->
      <geom class="door_solid" name="cabinet_left" pos="-0.204 0 0" size="0.016 0.106 0.15"/>
      <geom class="door_solid" name="cabinet_right" pos="0.204 0 0" size="0.016 0.106 0.15"/>
      <geom class="door_solid" name="cabinet_top" pos="0 0 0.138" size="0.188 0.106 0.012"/>
      <geom class="door_solid" name="cabinet_bottom" pos="0 0 -0.138" size="0.189 0.106 0.012"/>
      <geom class="door_solid" name="cabinet_back" pos="0 0.094 0" size="0.188 0.012 0.126"/>

      <!-- the door panel, hinged on its -x edge; opening is a negative angle -->
      <body pos="-0.185 -0.1 0" name="door_link">
        <joint name="doorjoint" type="hinge" axis="0 0 1" limited="true" range="-2 0"
               damping="2" armature="0.001"/>
        <geom class="door_solid" name="door_panel" pos="0.185 0 0" size="0.18 0.01 0.123"/>
        <!-- handle: a disk on the panel, a post toward the robot, and a grip bar parallel to
             the panel (cylinder axes: zaxis 0 1 0 = along y, zaxis 1 0 0 = along x) -->
        <geom class="door_handle_part" name="handle_disk" pos="0.325 -0.006 0"
              size="0.028 0.012" zaxis="0 1 0"/>
        <geom class="door_handle_part" name="handle_post" pos="0.325 -0.065 0"
              size="0.013 0.047" zaxis="0 1 0"/>
        <geom class="door_handle_part" name="handle_bar" pos="0.381 -0.12 0"
              size="0.019 0.075" zaxis="1 0 0"/>
        <geom class="door_handle_part" name="handle_grip" pos="0.395 -0.12 0"
              size="0.023 0.054" zaxis="1 0 0"/>
        <!-- the observed handle point: a massless, non-colliding marker at the spec's handle point
             (hinge + (0.3757, -0.1071, 0)), oriented like the genuine mesh geom's principal frame
             so that the (x,y,z,w) quaternion convention reads the same -->
        <geom name="handle" type="sphere" size="0.005" pos="0.3757 -0.1071 0"
              quat="0.151 0.691 -0.151 0.691" group="1" contype="0" conaffinity="0"
              rgba="0.9 0.2 0.2 1"/>
      </body>
    </body>

    <site name="goal" pos="-0.3 0.45 0.15" size="0.02" rgba="0 0.8 0 1"/>
  </worldbody>
</mujocoinclude>
