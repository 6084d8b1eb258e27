<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: a sensor fault. At t = 7 s sonar 1 (front left, 50 degrees) sticks (repeats
     its last reading) while the robot turns towards a wall (its true range falls from 2.2 m to
     under 1 m in the next 0.45 s): its sensory predictor must raise a mismatch percept within
     1 s. Without the fault, sonar 1's predictor raises none from 6.8 s to 19.5 s, so the
     mismatch is the fault's (tests/experiments/regression_scenarios_test.cpp). A stuck sonar is
     only seen when its range should change, so the time is this trajectory's: the episode
     changed with the mapping and the avoidance reflex of issue 15 (it was 20 s, then 17.4 s),
     and with the mapper's explained echoes (issue 15, session 10). At 12 s it works again.
     Schema: ../default.xml. -->
<scenario name="fault_stuck_sonar">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="51"/>
  <video enabled="false"/>
  <events>
    <stick_sonar at_s="7" index="1"/>
    <revive_sonar at_s="12" index="1"/>
  </events>
  <expectations>
    <post signal="mismatch" ws="physical" by="sonar_predictor_1" after_s="7" within_s="1"/>
    <metric path="bumper_events" max="4"/>
  </expectations>
</scenario>
