<!-- the drawer case and the sliding drawer (spec §2.5): defaults and bodies,
     included at the top level of a scene -->
<mujocoinclude>
  <default>
    <!-- collision solids of case and drawer, masses given per geom; stiff contacts
         (solimp 0.99 0.99 0.01, solref 0.01 1), the spec's puck settings (§2.1) -->
    <default class="drawer_solid">
      <geom type="box" group="4" contype="1" conaffinity="1" condim="3"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.4 0.65 0.4 1"/>
    </default>
  </default>
  <worldbody>
    <!-- the task moves this body to the sampled position P (on the table, z = 0) -->
    <body name="drawer" pos="0 0.9 0">
      <!-- static case, z from 0 to 0.168, open toward -y -->
      <body pos="0 0 0.084" name="drawercase_link">
        <geom class="drawer_solid" name="case_left" pos="-0.11 0 0" size="0.008 0.1 0.084"
              mass="0.05"/>
        <geom class="drawer_solid" name="case_right" pos="0.11 0 0" size="0.008 0.1 0.084"
              mass="0.05"/>
        <geom class="drawer_solid" name="case_back" pos="0 0.092 -0.008" size="0.102 0.008 0.076"
              mass="0.05"/>
        <geom class="drawer_solid" name="case_bottom" pos="0 -0.008 -0.07"
              size="0.102 0.092 0.014" mass="0.05"/>
        <geom class="drawer_solid" name="case_top" pos="0 0 0.076" size="0.102 0.1 0.008"
              mass="0.05"/>

        <!-- the drawer, sliding along y; pulling it out is a negative slide value -->
        <body pos="0 -0.01 0.006" name="drawer_link">
          <joint name="goal_slidey" type="slide" axis="0 1 0" limited="true" range="-0.16 0"
                 damping="2" armature="0.001"/>
          <geom class="drawer_solid" name="drawer_front" pos="0 -0.082 0.008"
                size="0.1 0.008 0.052" mass="0.04"/>
          <geom class="drawer_solid" name="drawer_back" pos="0 0.082 0.008"
                size="0.1 0.008 0.052" mass="0.04"/>
          <geom class="drawer_solid" name="drawer_left" pos="-0.092 0 0.008"
                size="0.008 0.074 0.052" mass="0.04"/>
          <geom class="drawer_solid" name="drawer_right" pos="0.092 0 0.008"
                size="0.008 0.074 0.052" mass="0.04"/>
          <geom class="drawer_solid" name="drawer_bottom" pos="0 0 -0.052" size="0.1 0.09 0.008"
                mass="0.04"/>
          <!-- handle: two posts toward the robot (along y) and a bar across them (along x) -->
          <geom class="drawer_solid" name="handle_post_left" type="capsule" pos="-0.05 -0.12 0"
                size="0.009 0.03" zaxis="0 1 0" mass="0.06" rgba="0.75 0.75 0.75 1"/>
          <geom class="drawer_solid" name="handle_post_right" type="capsule" pos="0.05 -0.12 0"
                size="0.009 0.03" zaxis="0 1 0" mass="0.06" rgba="0.75 0.75 0.75 1"/>
          <geom class="drawer_solid" name="handle_bar" type="capsule" pos="0 -0.15 0"
                size="0.009 0.05" zaxis="1 0 0" mass="0.06" rgba="0.75 0.75 0.75 1"/>
        </body>
      </body>
    </body>

    <site name="goal" pos="0 0.54 0.09" size="0.02" rgba="0 0.8 0 1"/>
  </worldbody>
</mujocoinclude>
