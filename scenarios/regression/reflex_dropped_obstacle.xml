<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: the reflex loop against an obstacle that appears. In the empty arena a box is
     dropped just ahead of the robot at the start and the robot is pushed into it at t = 0.1 s:
     the front bumper's press must be answered by the bump reflex within 20 ms, and the robot
     must not stay pressed against the box. Schema: ../default.xml. -->
<scenario name="reflex_dropped_obstacle">
  <world mjcf="../../models/mjcf/worlds/empty_arena.xml"/>
  <start x="0" y="0" theta="0"/>
  <model name="curiosity"/>
  <run duration_s="20" mode="lockstep" seed="12"/>
  <video enabled="false"/>
  <events>
    <drop_obstacle at_s="0" index="0" x="0.55" y="0"/>
    <push at_s="0.1" fx="500" fy="0" duration_ms="400"/>
  </events>
  <expectations>
    <bump_reflex within_ms="20" after_s="0.1" before_s="1"/>
    <metric path="bumper_events" min="1" max="4"/>
    <metric path="bump_max_duration_s" max="1"/>
    <metric path="counts.evasive_behaviors" min="1"/>
  </expectations>
</scenario>
