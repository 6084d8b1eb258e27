<?xml version="1.0" encoding="UTF-8"?>
<!-- A generated 20 m x 15 m building (cera world generate), curiosity model, 300 s. Another
     building: --set world.generate.seed=N. Schema: default.xml. -->
<scenario name="building">
  <world>
    <generate width_m="20" height_m="15" seed="1" speckle="0"/>
  </world>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
