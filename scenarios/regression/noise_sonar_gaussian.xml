<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: sonar range noise (Gaussian deviation and a bias) in the office, raised
     mid-episode by a scripted noise change. The map must still grow and the robot keep clear of
     the walls. Schema: ../default.xml. -->
<scenario name="noise_sonar_gaussian">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <noise>
    <sonar range_sd_m="0.03" bias_m="0.02"/>
  </noise>
  <model name="curiosity"/>
  <run duration_s="40" mode="lockstep" seed="41"/>
  <video enabled="false"/>
  <events>
    <set at_s="20" path="noise.sonar.range_sd_m" value="0.08"/>
  </events>
  <expectations>
    <coverage at_least="0.1"/>
    <metric path="bumper_events" max="6"/>
    <metric path="path_length_m" min="1"/>
  </expectations>
</scenario>
