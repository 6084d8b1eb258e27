<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: the mission loop (paper 3.1, loop b). Sixty seconds of exploring the office
     with the curiosity model: the mission layer's map must grow and the robot must travel,
     with few bumps. Schema: ../default.xml. -->
<scenario name="mission_office">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <model name="curiosity"/>
  <run duration_s="60" mode="lockstep" seed="21"/>
  <video enabled="false"/>
  <expectations>
    <coverage at_least="0.08" by_s="20"/>
    <coverage at_least="0.12"/>
    <metric path="path_length_m" min="0.8"/>
    <metric path="bumper_events" max="5"/>
    <metric path="counts.mission.wins" min="1"/>
  </expectations>
</scenario>
