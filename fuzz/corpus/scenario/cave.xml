<?xml version="1.0" encoding="UTF-8"?>
<scenario name="cave">
  <world map="../models/mjcf/maps/cave.yaml"/>
  <model name="curiosity"/>
  <run duration_s="600" mode="lockstep" seed="1"/>
</scenario>
