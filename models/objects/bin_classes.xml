<!-- the contact class of the bins (bins.xml) and of box-close's box; included at the top level
     of a scene -->
<mujoco>
  <default>
    <default class="bin_solid">
      <geom contype="0" conaffinity="1" condim="3" group="4" solimp="0.99 0.99 0.01"
            solref="0.01 1" rgba="0.55 0.6 0.7 1"/>
    </default>
  </default>
</mujoco>
