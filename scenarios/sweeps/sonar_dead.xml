<?xml version="1.0" encoding="UTF-8"?>
<!--
  Dead sonar transducers (issue 15): none, two (2 and 5: the front-side pair) or four (1, 3, 4
  and 6: every other one), for the null and curiosity models, from random start poses in the
  office, seeds 1 to 5 (3 x 2 x 5 = 30 episodes of 120 s):
      cera sweep scenarios/sweeps/sonar_dead.xml -j 2
  Schema: scenarios/sweeps/sonar_noise.xml.
-->
<sweep name="sonar_dead">
  <scenario file="../default.xml"/>
  <seeds values="1-5"/>
  <set path="run.duration_s" value="120"/>
  <set path="start.random" value="true"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="noise.sonar.dead" values="none, 2 5, 1 3 4 6"/>
  <vary path="model.name" values="null, curiosity"/>
</sweep>
