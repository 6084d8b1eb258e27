<mujoco model="scene">
  <!--
    What every world shares: the renderer's settings, a textured floor, lights, the `wall`
    default class and four spare obstacles. Worlds include it next to ../pioneer3dx.xml; the
    worlds that src/robots generates from floor plans include it too.

    Geom groups: 0 = floor, 1 = walls and obstacles (what sonar rays and the ground-truth map
    see), 2 = the robot. Walls and obstacles collide through contype/conaffinity bit 2.

    obstacle0..obstacle3 are mocap bodies holding a 0.3 x 0.3 x 0.5 m box each, parked under
    the floor; a scripted event moves one into place (robots::Simulation::place_obstacle).
  -->
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.05 0.05 0.05"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.80" rgb2="0.15 0.18 0.25"
             width="32" height="32"/>
    <texture name="floor_checker" type="2d" builtin="checker" rgb1="0.72 0.70 0.66"
             rgb2="0.62 0.60 0.56" width="256" height="256"/>
    <material name="floor" texture="floor_checker" texrepeat="1 1" texuniform="true" reflectance="0"/>
    <material name="wall" rgba="0.82 0.80 0.74 1"/>
    <material name="furniture" rgba="0.55 0.40 0.25 1"/>
    <material name="obstacle" rgba="0.20 0.45 0.75 1"/>
  </asset>

  <default>
    <default class="wall">
      <geom type="box" group="1" contype="2" conaffinity="2" friction="0.3 0.005 0.0001"
            material="wall"/>
    </default>
    <default class="furniture">
      <geom group="1" contype="2" conaffinity="2" friction="0.3 0.005 0.0001" material="furniture"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 10" dir="-0.3 -0.2 -1" castshadow="true"
           diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" size="0 0 0.05" group="0" contype="1" conaffinity="1"
          friction="1.0 0.005 0.0001" material="floor"/>

    <body name="obstacle0" mocap="true" pos="100 100 -5">
      <geom name="obstacle0_box" class="furniture" type="box" size="0.15 0.15 0.25" material="obstacle"/>
    </body>
    <body name="obstacle1" mocap="true" pos="101 100 -5">
      <geom name="obstacle1_box" class="furniture" type="box" size="0.15 0.15 0.25" material="obstacle"/>
    </body>
    <body name="obstacle2" mocap="true" pos="102 100 -5">
      <geom name="obstacle2_box" class="furniture" type="box" size="0.15 0.15 0.25" material="obstacle"/>
    </body>
    <body name="obstacle3" mocap="true" pos="103 100 -5">
      <geom name="obstacle3_box" class="furniture" type="box" size="0.15 0.15 0.25" material="obstacle"/>
    </body>
  </worldbody>
</mujoco>
