<mujoco model="office">
  <!--
    An office floor, 12 m x 9 m inside (inner faces of the outer walls at x = +-6 m, y = +-4.5 m):
    a corridor 1.6 m wide along the x axis (y = -0.8 .. 0.8) and five rooms off it, each
    reached through a 1.0 m doorway; two of the north rooms also connect through a doorway.
    Walls are 0.1 m thick, 0.5 m high. Some furniture: boxes (one turned 30 degrees) and
    cylinders, so that sonar sees every surface type.

      north rooms:  N1 x -6..-2 (door x -4.5..-3.5)   N2 x -2..2 (door x -0.5..0.5)
                    N3 x 2..6 (door x 3.5..4.5); N1-N2 door in x = -2 at y 2.5..3.5
      south rooms:  S1 x -6..0 (door x -3.5..-2.5)    S2 x 0..6 (door x 2.5..3.5)

    Default start pose: x = 0, y = 0, theta = 0 (the corridor's middle, facing east); also in
    <custom><numeric name="start_pose"> (x m, y m, theta rad).
  -->
  <include file="../pioneer3dx.xml"/>
  <include file="../scene.xml"/>

  <custom>
    <numeric name="start_pose" data="0 0 0"/>
  </custom>

  <worldbody>
    <!-- outer walls -->
    <geom name="wall_north" class="wall" pos="0 4.55 0.25" size="6.1 0.05 0.25"/>
    <geom name="wall_south" class="wall" pos="0 -4.55 0.25" size="6.1 0.05 0.25"/>
    <geom name="wall_east" class="wall" pos="6.05 0 0.25" size="0.05 4.5 0.25"/>
    <geom name="wall_west" class="wall" pos="-6.05 0 0.25" size="0.05 4.5 0.25"/>

    <!-- corridor, north side (centre line y = 0.85), doorways at x -4.5..-3.5, -0.5..0.5, 3.5..4.5 -->
    <geom name="corridor_north_0" class="wall" pos="-5.25 0.85 0.25" size="0.75 0.05 0.25"/>
    <geom name="corridor_north_1" class="wall" pos="-2.0 0.85 0.25" size="1.5 0.05 0.25"/>
    <geom name="corridor_north_2" class="wall" pos="2.0 0.85 0.25" size="1.5 0.05 0.25"/>
    <geom name="corridor_north_3" class="wall" pos="5.25 0.85 0.25" size="0.75 0.05 0.25"/>
    <!-- corridor, south side (centre line y = -0.85), doorways at x -3.5..-2.5, 2.5..3.5 -->
    <geom name="corridor_south_0" class="wall" pos="-4.75 -0.85 0.25" size="1.25 0.05 0.25"/>
    <geom name="corridor_south_1" class="wall" pos="0 -0.85 0.25" size="2.5 0.05 0.25"/>
    <geom name="corridor_south_2" class="wall" pos="4.75 -0.85 0.25" size="1.25 0.05 0.25"/>

    <!-- room dividers -->
    <geom name="divider_n1_n2_0" class="wall" pos="-2.0 1.7 0.25" size="0.05 0.8 0.25"/>
    <geom name="divider_n1_n2_1" class="wall" pos="-2.0 4.0 0.25" size="0.05 0.5 0.25"/>
    <geom name="divider_n2_n3" class="wall" pos="2.0 2.7 0.25" size="0.05 1.8 0.25"/>
    <geom name="divider_s1_s2" class="wall" pos="0 -2.7 0.25" size="0.05 1.8 0.25"/>

    <!-- furniture -->
    <geom name="n1_desk" class="furniture" type="box" pos="-4.6 3.7 0.375" size="0.6 0.3 0.375"/>
    <geom name="n2_armchair" class="furniture" type="box" pos="1.0 3.4 0.2" euler="0 0 30"
          size="0.35 0.35 0.2"/>
    <geom name="n3_column" class="furniture" type="cylinder" pos="4.9 3.3 0.5" size="0.2 0.5"/>
    <geom name="s1_cabinet" class="furniture" type="box" pos="-5.6 -2.8 0.5" size="0.25 0.6 0.5"/>
    <geom name="s2_table" class="furniture" type="box" pos="3.6 -3.3 0.375" size="0.8 0.45 0.375"/>
    <geom name="s2_bin" class="furniture" type="cylinder" pos="0.6 -4.0 0.3" size="0.18 0.3"/>
  </worldbody>
</mujoco>
