<sweep name="too_large">
  <scenario file="default.xml"/>
  <seeds values="1-1000"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1"/>
  <vary path="noise.sonar.bias_m" values="0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1"/>
</sweep>
