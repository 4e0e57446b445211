<!-- the shelf of shelf-place (MT50 spec P4.8), primitive boxes in the shelf's frame (origin on
     the table): open toward -y, a board with its top at z 0.25, a lower board, a plinth, a back
     panel, two side walls and a roof; site `goal` 5 cm above the board. Included inside the
     scene's static body `shelf`. -->
<mujoco>
  <geom name="shelf_side1" type="box" size="0.01 0.1 0.32" pos="0.11 0 0.32" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.55 0.4 0.3 1"/>
  <geom name="shelf_side2" type="box" size="0.01 0.1 0.32" pos="-0.11 0 0.32" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.55 0.4 0.3 1"/>
  <geom name="shelf_roof" type="box" size="0.12 0.1 0.01" pos="0 0 0.65" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.55 0.4 0.3 1"/>
  <geom name="shelf_board" type="box" size="0.1 0.095 0.01" pos="0 -0.015 0.24" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.6 0.45 0.35 1"/>
  <geom name="shelf_board_low" type="box" size="0.1 0.095 0.01" pos="0 -0.015 0.05" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.6 0.45 0.35 1"/>
  <geom name="shelf_back" type="box" size="0.1 0.01 0.32" pos="0 0.09 0.32" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.55 0.4 0.3 1"/>
  <geom name="shelf_plinth" type="box" size="0.1 0.088 0.021" pos="0 -0.008 0.021" group="4"
        contype="0" conaffinity="1" condim="3" solimp="0.99 0.99 0.01" solref="0.01 1"
        rgba="0.5 0.35 0.25 1"/>
  <site name="goal" pos="0 0 0.3" size="0.02" rgba="0.9 0.1 0.1 0.5"/>
</mujoco>
