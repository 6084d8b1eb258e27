<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: lost and spurious sonar echoes (dropouts, readings at max range) and specular
     loss, in the maze. The sensory predictors must flag mismatches; the map must still grow.
     Schema: ../default.xml. -->
<scenario name="noise_sonar_dropout">
  <world mjcf="../../models/mjcf/worlds/maze.xml"/>
  <robot>
    <sonar specular_loss="true"/>
  </robot>
  <noise>
    <sonar dropout_probability="0.05" spurious_max_range_probability="0.03"/>
  </noise>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="42"/>
  <video enabled="false"/>
  <expectations>
    <coverage at_least="0.05"/>
    <metric path="counts.mismatch_percepts" min="1"/>
    <metric path="bumper_events" max="6"/>
  </expectations>
</scenario>
