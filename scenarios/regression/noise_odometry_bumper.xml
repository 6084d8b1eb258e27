<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: odometry drift (wheel scale errors and slip) and two dead rear bumper panels,
     in the office. The robot must still map and travel. Schema: ../default.xml. -->
<scenario name="noise_odometry_bumper">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <noise>
    <bumper dead_panels="7 8"/>
    <odometry left_scale_error="0.02" right_scale_error="-0.02" slip_sd_per_sqrt_rad="0.02"/>
  </noise>
  <model name="curiosity"/>
  <run duration_s="40" mode="lockstep" seed="43"/>
  <video enabled="false"/>
  <expectations>
    <coverage at_least="0.1"/>
    <metric path="path_length_m" min="1"/>
    <metric path="bumper_events" max="6"/>
  </expectations>
</scenario>
