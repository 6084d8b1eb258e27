<?xml version="1.0" encoding="UTF-8"?>
<scenario name="simple_rooms">
  <world map="../models/mjcf/maps/simple_rooms.yaml"/>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
