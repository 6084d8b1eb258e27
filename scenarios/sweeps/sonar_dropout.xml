<?xml version="1.0" encoding="UTF-8"?>
<!--
  Sonar dropout ablation (issue 15): each reading lost with probability 0, 0.1, 0.3 or 0.6, for
  the null and curiosity models, from random start poses in the office, seeds 1 to 5
  (4 x 2 x 5 = 40 episodes of 120 s). With honest mapping coverage cannot rise with the fault:
      cera sweep scenarios/sweeps/sonar_dropout.xml -j 2
  Schema: scenarios/sweeps/sonar_noise.xml.
-->
<sweep name="sonar_dropout">
  <scenario file="../default.xml"/>
  <seeds values="1-5"/>
  <set path="run.duration_s" value="120"/>
  <set path="start.random" value="true"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="noise.sonar.dropout_probability" values="0, 0.1, 0.3, 0.6"/>
  <vary path="model.name" values="null, curiosity"/>
</sweep>
