<scenario>
  <world mjcf="../models/mjcf/worlds/office.xml"/>
  <robot><sonar max_incidence_deg="0" min_range_m="6" period_ms="3"/></robot>
  <noise><odometry left_scale_error="1e15" right_scale_error="-1" slip_sd_per_sqrt_rad="1e300"/></noise>
  <run watchdog_ms="1"/>
</scenario>
