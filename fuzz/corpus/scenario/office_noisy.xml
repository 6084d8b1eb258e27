<?xml version="1.0" encoding="UTF-8"?>
<scenario name="office_noisy">
  <world mjcf="../models/mjcf/worlds/office.xml"/>
  <robot>
    <sonar specular_loss="true"/>
  </robot>
  <noise>
    <sonar range_sd_m="0.03" dropout_probability="0.02" spurious_max_range_probability="0.01" dead="5"/>
    <odometry left_scale_error="0.01" right_scale_error="-0.01" slip_sd_per_sqrt_rad="0.01"/>
  </noise>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
