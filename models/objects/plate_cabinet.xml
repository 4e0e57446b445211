<!-- the plate-slide cabinet's colliders (MT50 spec P4.1), primitive geoms only, in the cabinet's
     own frame: open toward local -y (mouth at y -0.07), back panel toward +y, 20 cm wide along
     local x, 17.4 cm high. Included inside the scene's static body `puck_goal`, which places and
     turns it (plate-slide-back-side turns it 1.57 rad about z, so the mouth faces world +x). -->
<mujoco>
  <!-- the back panel, 5 mm thick, leaning toward the mouth as it rises (y 0.079 -> 0.037) -->
  <geom name="cabinet_back" type="box" size="0.103 0.0025 0.0866" pos="0 0.058 0.093"
        euler="0.245 0 0" group="4" contype="1" conaffinity="1" condim="3"
        solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.4 0.4 0.45 1"/>
  <!-- the two side panels, 7 mm thick -->
  <geom name="cabinet_side1" type="box" size="0.0035 0.06 0.084" pos="0.1015 -0.01 0.093"
        group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
        solref="0.01 1" rgba="0.4 0.4 0.45 1"/>
  <geom name="cabinet_side2" type="box" size="0.0035 0.06 0.084" pos="-0.1015 -0.01 0.093"
        group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
        solref="0.01 1" rgba="0.4 0.4 0.45 1"/>
  <!-- the roof -->
  <geom name="cabinet_roof" type="box" size="0.103 0.05375 0.0025" pos="0 -0.01625 0.1765"
        group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
        solref="0.01 1" rgba="0.4 0.4 0.45 1"/>
  <!-- the frame: bottom rails (the plate runs between them), front posts, top and back bars -->
  <geom name="cabinet_rail1" type="capsule" size="0.008" fromto="0.1 -0.069 0.009 0.1 0.077 0.009"
        group="4" contype="1" conaffinity="1" condim="3" solimp="0.99 0.99 0.01"
        solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
  <geom name="cabinet_rail2" type="capsule" size="0.008"
        fromto="-0.1 -0.069 0.009 -0.1 0.077 0.009" group="4" contype="1" conaffinity="1"
        condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
  <geom name="cabinet_post1" type="capsule" size="0.008"
        fromto="0.1 -0.0685 0.009 0.1 -0.0685 0.173" group="4" contype="1" conaffinity="1"
        condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
  <geom name="cabinet_post2" type="capsule" size="0.008"
        fromto="-0.1 -0.0685 0.009 -0.1 -0.0685 0.173" group="4" contype="1" conaffinity="1"
        condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
  <geom name="cabinet_topbar" type="capsule" size="0.008"
        fromto="-0.1 -0.0685 0.174 0.1 -0.0685 0.174" group="4" contype="1" conaffinity="1"
        condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
  <geom name="cabinet_backbar" type="capsule" size="0.008"
        fromto="-0.1 0.077 0.009 0.1 0.077 0.009" group="4" contype="1" conaffinity="1"
        condim="3" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.3 0.3 0.3 1"/>
</mujoco>
