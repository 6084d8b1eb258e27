<?xml version="1.0" encoding="UTF-8"?>
<!-- Stage's cave floor plan (a 16 m x 16 m map_server map), curiosity model, 600 s.
     Schema: default.xml. -->
<scenario name="cave">
  <world map="../models/mjcf/maps/cave.yaml"/>
  <model name="curiosity"/>
  <run duration_s="600" mode="lockstep" seed="1"/>
</scenario>
