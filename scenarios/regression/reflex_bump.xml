<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: the reflex loop (paper 3.1, loop a). The robot starts in the office corridor
     facing its north wall and is pushed into it at t = 2 s: the bump reflex must answer the
     press within 20 ms of simulated time, and the evasive behavior must follow. Schema:
     ../default.xml. -->
<scenario name="reflex_bump">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <start x="1.5" y="0.3" theta="1.5707963267948966"/>
  <model name="curiosity"/>
  <run duration_s="20" mode="lockstep" seed="11"/>
  <video enabled="false"/>
  <events>
    <push at_s="2" fx="0" fy="400" duration_ms="400"/>
  </events>
  <expectations>
    <bump_reflex within_ms="20" after_s="2" before_s="3"/>
    <bump_reflex within_ms="20"/>
    <metric path="bumper_events" min="1" max="4"/>
    <metric path="counts.evasive_behaviors" min="1"/>
    <metric path="bump_max_duration_s" max="1"/>
  </expectations>
</scenario>
