<scenario name="everything">
  <world mjcf="../models/mjcf/worlds/office.xml"/>
  <start x="0.5" y="-0.5" theta="1.57"/>
  <robot>
    <sonar enabled="true" rays_per_cone="5" cone_aperture_deg="30" min_range_m="0.1" max_range_m="5" period_ms="40" specular_loss="true" max_incidence_deg="22.5"/>
    <bumper press_threshold_n="1"/>
    <motor max_speed_mps="1.2" max_turn_rate_radps="5.2"/>
  </robot>
  <noise>
    <sonar range_sd_m="0.02" bias_m="0" dropout_probability="0.01" spurious_max_range_probability="0" dead="3" stuck="5 6"/>
    <bumper dead_panels="7"/>
    <odometry left_scale_error="0.01" right_scale_error="0" slip_sd_per_sqrt_rad="0.01"/>
  </noise>
  <model name="curiosity" period_ms="100"><params/></model>
  <cranium workers="2"/>
  <run duration_s="30" mode="fast" seed="7" cycle_period_ms="10" realtime_factor="1"/>
  <video enabled="false" width="320" height="240" fps="15"/>
  <trace level="commands"/>
</scenario>
