<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: the simple_rooms floor plan (../shared/maps/simple_rooms.yaml) with the curiosity
     model. Schema:
     ../default.xml. -->
<scenario name="map_simple_rooms">
  <world map="../../models/mjcf/maps/simple_rooms.yaml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="62"/>
  <video enabled="false"/>
  <expectations>
    <coverage at_least="0.02"/>
    <metric path="path_length_m" min="1"/>
    <metric path="bumper_events" max="6"/>
  </expectations>
</scenario>
