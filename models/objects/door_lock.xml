<!-- the locked cabinet door of door-lock and door-unlock (MT50 spec P2.4, P2.5), primitive geoms
     only: door-open's cabinet with a fixed door, a box handle 5 cm lower than door-open's (only
     an obstacle here) and a lock arm on a hinge along +y (into the door): at 0 it points +x, at
     1.57 it hangs tip down. Included at the top level of a scene. -->
<mujocoinclude>
  <default>
    <!-- collision solids: group 4, stiff contacts, touch everything -->
    <default class="doorlock_solid">
      <geom type="box" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.35 0.37 0.4 1"/>
    </default>
  </default>
  <worldbody>
    <!-- the task moves this body to the sampled door position D -->
    <body name="door" pos="0 0.85 0.15">
      <!-- the cabinet shell of door-open, open toward -y (the robot) -->
      <body name="doorlockA">
        <geom class="doorlock_solid" name="cabinet_left" pos="-0.204 0 0" size="0.016 0.106 0.15"/>
        <geom class="doorlock_solid" name="cabinet_right" pos="0.204 0 0" size="0.016 0.106 0.15"/>
        <geom class="doorlock_solid" name="cabinet_top" pos="0 0 0.138" size="0.188 0.106 0.012"/>
        <geom class="doorlock_solid" name="cabinet_bottom" pos="0 0 -0.138"
              size="0.189 0.106 0.012"/>
        <geom class="doorlock_solid" name="cabinet_back" pos="0 0.094 0" size="0.188 0.012 0.126"/>
      </body>

      <!-- the door, fixed shut: panel, lock base and the box handle -->
      <body pos="-0.185 -0.1 0" name="door_link">
        <geom class="doorlock_solid" name="door_panel" pos="0.185 0 0" size="0.184 0.01 0.124"/>
        <geom class="doorlock_solid" name="lock_base" pos="0.185 -0.009 0.061"
              size="0.047 0.013 0.047"/>
        <geom class="doorlock_solid" name="handle_base" pos="0.325 -0.006 -0.05"
              size="0.028 0.012 0.028" rgba="0.75 0.75 0.75 1"/>
        <geom class="doorlock_solid" name="handle_post" pos="0.325 -0.065 -0.05"
              size="0.013 0.047 0.013" rgba="0.75 0.75 0.75 1"/>
        <geom class="doorlock_solid" name="handle_bar" pos="0.381 -0.12 -0.05"
              size="0.075 0.019 0.019" rgba="0.75 0.75 0.75 1"/>
        <geom class="doorlock_solid" name="handle_grip" pos="0.395 -0.12 -0.05"
              size="0.054 0.023 0.023" rgba="0.75 0.75 0.75 1"/>

        <!-- the lock arm (1 g): a positive angle swings its tip down -->
        <body pos="0.185 -0.018 0.061" name="lock_link">
          <joint name="lock_hinge" type="hinge" axis="0 1 0" limited="true" range="0 1.57"
                 damping="2" armature="0.001"/>
          <geom class="doorlock_solid" name="lock_arm" pos="0.042 -0.024 0"
                size="0.05 0.019 0.01" mass="0.001" rgba="0.8 0.15 0.15 1"/>
          <!-- top and bottom of the arm's tip -->
          <site name="lockStartLock" pos="0.09 -0.04 0.01" size="0.005" group="3"
                rgba="0 0.8 0 1"/>
          <site name="lockStartUnlock" pos="0.09 -0.04 -0.01" size="0.005" group="3"
                rgba="0.8 0 0 1"/>
        </body>
      </body>
    </body>

    <!-- goal markers (cosmetic) -->
    <site name="goal_lock" pos="0 0.69 0.11" size="0.01" rgba="0 0.8 0 0.5"/>
    <site name="goal_unlock" pos="0.1 0.69 0.21" size="0.01" rgba="0.8 0 0 0.5"/>
  </worldbody>
</mujocoinclude>
