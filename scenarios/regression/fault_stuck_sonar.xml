<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: a sensor fault. At t = 20 s sonar 1 (front left, 50 degrees) sticks (repeats
     its last reading) while the robot drives towards the wall it faces (its true range falls
     from 1.5 m to 1.1 m in the next 0.45 s): its sensory predictor must raise a mismatch
     percept within 1 s. Without the fault, sonar 1's predictor raises none from 18.8 s to
     21.9 s, so the mismatch is the fault's (tests/experiments/regression_scenarios_test.cpp).
     A stuck sonar is only seen when its range should change: from 9.5 s to 17.7 s this robot
     stands still facing a corner, where a stuck sonar reads what a working one would. At 25 s
     it works again. Schema: ../default.xml. -->
<scenario name="fault_stuck_sonar">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="51"/>
  <video enabled="false"/>
  <events>
    <stick_sonar at_s="20" index="1"/>
    <revive_sonar at_s="25" index="1"/>
  </events>
  <expectations>
    <post signal="mismatch" ws="physical" by="sonar_predictor_1" after_s="20" within_s="1"/>
    <metric path="bumper_events" max="4"/>
  </expectations>
</scenario>
