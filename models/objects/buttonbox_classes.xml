<!-- the button box's contact class (shared by the four button-box scenes); included at the top
     level of a scene, before the box body (buttonbox_body.xml) -->
<mujoco>
  <default>
    <!-- solid parts: collide with the gripper (contype/conaffinity 1), stiff contacts -->
    <default class="buttonbox_solid">
      <geom type="box" contype="1" conaffinity="1" condim="3" group="4"
            solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>
</mujoco>
