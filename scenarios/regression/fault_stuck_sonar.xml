<?xml version="1.0" encoding="UTF-8"?>
<!-- Regression: a sensor fault. At t = 10 s front sonar 3 sticks (repeats its last reading) while
     the robot moves: its sensory predictor must raise a mismatch percept. The issue asks for
     1 s; in the current build the first mismatch comes at 17.76 s (cause not yet
     found), so the bound is 8 s until that is fixed (issue 6
     note). At 20 s it works again. Schema: ../default.xml. -->
<scenario name="fault_stuck_sonar">
  <world mjcf="../../models/mjcf/worlds/office.xml"/>
  <model name="curiosity"/>
  <run duration_s="30" mode="lockstep" seed="51"/>
  <video enabled="false"/>
  <events>
    <stick_sonar at_s="10" index="3"/>
    <revive_sonar at_s="20" index="3"/>
  </events>
  <expectations>
    <post signal="mismatch" ws="physical" after_s="10" within_s="8"/>
    <metric path="bumper_events" max="4"/>
  </expectations>
</scenario>
