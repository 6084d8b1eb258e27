<?xml version="1.0" encoding="UTF-8"?>
<!--
  Domain randomization over buildings: four generated 20 m x 15 m buildings (world.generate.seed;
  each episode makes its building and keeps building.yaml and building.png in its folder), two
  cognitive models, seeds 1 to 3 (4 x 2 x 3 = 24 episodes of 120 s). Run it with
      cera sweep scenarios/sweeps/buildings.xml -j 2
  Schema: scenarios/sweeps/sonar_noise.xml.
-->
<sweep name="buildings">
  <scenario file="../default.xml"/>
  <seeds values="1-3"/>
  <set path="world.generate.width_m" value="20"/>
  <set path="world.generate.height_m" value="15"/>
  <set path="run.duration_s" value="120"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="world.generate.seed" values="1, 2, 3, 4"/>
  <vary path="model.name" values="curiosity, frontier"/>
</sweep>
