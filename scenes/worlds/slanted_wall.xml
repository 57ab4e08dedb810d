<!--
  A room with walls the safety layer avoids: boxes of the world body that collide (contype 1) are
  taken as walls (src/safety/README.md, Walls). One long wall turned 30 degrees about z across the
  middle, and one axis-aligned wall along y = -2.5. tests/safety/walls_test.cc flies into both.
-->
<mujoco model="slanted_wall">
  <option timestep="0.001" gravity="0 0 -9.81" density="0" viscosity="0"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <material name="wall" rgba="0.8 0.5 0.4 0.6"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="6 6 0.1" rgba="0.8 0.8 0.8 1" contype="1" conaffinity="1"/>
    <geom name="slanted" type="box" pos="1.5 0 1.5" euler="0 0 30" size="0.05 4 1.5" material="wall"
          contype="1" conaffinity="1"/>
    <geom name="south" type="box" pos="0 -2.5 1.5" size="5 0.05 1.5" material="wall" contype="1" conaffinity="1"/>
  </worldbody>
</mujoco>
