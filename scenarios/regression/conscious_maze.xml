<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: the conscious loop (paper 3.2, loop c). In the maze the curiosity model reads
     the explicit content and points attention with context commands; at t = 15 s its fear gain
     is changed mid-episode (the model is rebuilt with it) and it must go on commanding.
     Schema: ../default.xml. -->
<scenario name="conscious_maze">
  <world mjcf="../../models/mjcf/worlds/maze.xml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="31"/>
  <video enabled="false"/>
  <events>
    <set at_s="15" path="model.params.fear_gain" value="0.5"/>
  </events>
  <expectations>
    <metric path="counts.core_cycles" min="290"/>
    <metric path="counts.context_commands" min="1"/>
    <post signal="novelty" ws="mission" after_s="0" within_s="15"/>
    <coverage at_least="0.05"/>
  </expectations>
</scenario>
