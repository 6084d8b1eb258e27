<sweep>
  <scenario file="default.xml"/>
  <seeds values="1-2"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.0, 0e0, 0.02"/>
  <set path="noise.sonar.dead" value="1,2"/>
</sweep>
