<?xml version="1.0" encoding="UTF-8"?>
<scenario name="maze">
  <world mjcf="../models/mjcf/worlds/maze.xml"/>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
