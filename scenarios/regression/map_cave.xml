<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: Stage's cave floor plan (../shared/maps/cave.yaml) with the curiosity model.
     Schema: ../default.xml. -->
<scenario name="map_cave">
  <world map="../../models/mjcf/maps/cave.yaml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="61"/>
  <video enabled="false"/>
  <expectations>
    <coverage at_least="0.02"/>
    <metric path="path_length_m" min="2"/>
    <metric path="bumper_events" max="6"/>
  </expectations>
</scenario>
