<?xml version="1.0" encoding="UTF-8"?>
<!-- The 8 m x 8 m maze, curiosity model, 300 s. Schema: default.xml. -->
<scenario name="maze">
  <world mjcf="../models/mjcf/worlds/maze.xml"/>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
