<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: sensors dying and coming back. Sonar 5 is dead from the start; at t = 8 s
     sonars 0 and 7 die too and the front bumper's middle panel; all come back at 18 s. The
     predictors must notice the lost echoes (a mismatch within 1 s), the map must still grow.
     Schema: ../default.xml. -->
<scenario name="fault_dead_sensors">
  <world mjcf="../../models/mjcf/worlds/maze.xml"/>
  <noise>
    <sonar dead="5"/>
  </noise>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="52"/>
  <video enabled="false"/>
  <events>
    <kill_sonar at_s="8" index="0"/>
    <kill_sonar at_s="8" index="7"/>
    <kill_bumper at_s="8" index="2"/>
    <revive_sonar at_s="18" index="0"/>
    <revive_sonar at_s="18" index="7"/>
    <revive_sonar at_s="18" index="5"/>
    <revive_bumper at_s="18" index="2"/>
  </events>
  <expectations>
    <post signal="mismatch" ws="physical" after_s="8" within_s="1"/>
    <coverage at_least="0.05"/>
  </expectations>
</scenario>
