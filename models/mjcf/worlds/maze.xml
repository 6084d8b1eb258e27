<mujoco model="maze">
  <!--
    An 8 m x 8 m maze of 5 x 5 cells, 1.6 m apart (inner faces of the outer walls at x, y = +-4 m);
    walls are 0.1 m thick, so every corridor is 1.5 m wide. A spanning-tree maze grown from the
    centre cell, with two extra openings that make loops. Cell map (S = start, north up):

      +--+--+--+--+--+
      |        |     |
      +  +  +--+  +  +
      |  |  |     |  |
      +--+  +  +--+  +
      |     |S |  |  |
      +  +--+--+  +  +
      |        |     |
      +  +  +--+  +--+
      |              |
      +--+--+--+--+--+

    Default start pose: x = 0, y = 0, theta = 90 degrees (the centre cell, facing its only
    opening, north); also in <custom><numeric name="start_pose"> (x m, y m, theta rad).
  -->
  <include file="../pioneer3dx.xml"/>
  <include file="../scene.xml"/>

  <custom>
    <numeric name="start_pose" data="0 0 1.5707963267948966"/>
  </custom>

  <worldbody>
    <geom name="wall_north" class="wall" pos="0 4.05 0.25" size="4.1 0.05 0.25"/>
    <geom name="wall_south" class="wall" pos="0 -4.05 0.25" size="4.1 0.05 0.25"/>
    <geom name="wall_east" class="wall" pos="4.05 0 0.25" size="0.05 4.0 0.25"/>
    <geom name="wall_west" class="wall" pos="-4.05 0 0.25" size="0.05 4.0 0.25"/>
    <geom name="maze_wall_0" class="wall" pos="-2.400 1.600 0.25" size="0.05 0.850 0.25"/>
    <geom name="maze_wall_1" class="wall" pos="-0.800 0.800 0.25" size="0.05 1.650 0.25"/>
    <geom name="maze_wall_2" class="wall" pos="0.800 -0.800 0.25" size="0.05 1.650 0.25"/>
    <geom name="maze_wall_3" class="wall" pos="0.800 3.175 0.25" size="0.05 0.825 0.25"/>
    <geom name="maze_wall_4" class="wall" pos="2.400 0.800 0.25" size="0.05 1.650 0.25"/>
    <geom name="maze_wall_5" class="wall" pos="0.000 -2.400 0.25" size="0.850 0.05 0.25"/>
    <geom name="maze_wall_6" class="wall" pos="3.175 -2.400 0.25" size="0.825 0.05 0.25"/>
    <geom name="maze_wall_7" class="wall" pos="-0.800 -0.800 0.25" size="1.650 0.05 0.25"/>
    <geom name="maze_wall_8" class="wall" pos="-3.175 0.800 0.25" size="0.825 0.05 0.25"/>
    <geom name="maze_wall_9" class="wall" pos="1.600 0.800 0.25" size="0.850 0.05 0.25"/>
    <geom name="maze_wall_10" class="wall" pos="0.000 2.400 0.25" size="0.850 0.05 0.25"/>
  </worldbody>
</mujoco>
