<?xml version="1.0" encoding="UTF-8"?>
<!-- The simple_rooms floor plan (map_server map), curiosity model, 300 s. Schema: default.xml. -->
<scenario name="simple_rooms">
  <world map="../models/mjcf/maps/simple_rooms.yaml"/>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
