<sweep name="sonar_noise">
  <scenario file="default.xml"/>
  <seeds values="1-5"/>
  <set path="run.duration_s" value="120"/>
  <set path="video.enabled" value="false"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.02, 0.05, 0.1"/>
  <vary path="model.name" values="curiosity, frontier"/>
</sweep>
