<mujoco model="empty_arena">
  <!--
    A walled 6 m x 6 m square (inner faces at x, y = +-3 m), nothing inside.
    Default start pose: x = 0, y = 0, theta = 0 (the centre, facing +x); also in
    <custom><numeric name="start_pose"> (x m, y m, theta rad), which src/robots reads.
  -->
  <include file="../pioneer3dx.xml"/>
  <include file="../scene.xml"/>

  <custom>
    <numeric name="start_pose" data="0 0 0"/>
  </custom>

  <worldbody>
    <geom name="wall_north" class="wall" pos="0 3.05 0.25" size="3.1 0.05 0.25"/>
    <geom name="wall_south" class="wall" pos="0 -3.05 0.25" size="3.1 0.05 0.25"/>
    <geom name="wall_east" class="wall" pos="3.05 0 0.25" size="0.05 3.0 0.25"/>
    <geom name="wall_west" class="wall" pos="-3.05 0 0.25" size="0.05 3.0 0.25"/>
  </worldbody>
</mujoco>
