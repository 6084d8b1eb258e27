<mujoco model="pioneer3dx">
  <!--
    Pioneer 3DX (MobileRobots), for MuJoCo 2.2.2. Included by every world (worlds/*.xml) and by
    the worlds that src/robots generates from floor plans.

    Robot frame: x forward, y to the left, z up; the origin is the midpoint of the wheel axle, on
    the floor. Sizes follow Webots' model: 0.485 m long (bumper to bumper), 0.381 m wide, 0.217 m
    high, 9 kg; wheels of radius 0.0975 m on a 0.33 m track; a rear caster.

    Names are a contract with src/robots, the renderer and the experiments; do not rename:
      body pioneer (free joint pioneer_root); sites sonar0..sonar7 (the front ring of the ARIA
      parameter file p3dx.p, each site's +z axis is its cone axis); sites bumper_front_0..4 at
      -52, -19, 0, 19, 52 degrees and bumper_rear_0..4 at 128, 161, 180, 199, 232 degrees, each
      enclosing one panel geom, with one touch sensor per site; wheel joints left_wheel and
      right_wheel (positive = forward) with jointpos sensors; velocity actuators
      left_wheel_motor and right_wheel_motor (ctrl in rad/s).

    Geom groups: 2 = robot (the tyres' floor-contact balls are in it too, but invisible: alpha
    0), 4 = sensor sites (hidden unless the renderer asks).
    Collision bits: contype 1 touches the floor, contype/conaffinity 2 touches walls and
    obstacles (worlds put those in group 1 with contype = conaffinity = 2, the floor has 1).
  -->
  <compiler angle="degree" inertiafromgeom="auto"/>
  <!--
    2 ms Euler steps. The wheel servos (kv 3, armature 0.005) stay stable at this step even
    with a wheel off the floor (kv dt / inertia < 1); MuJoCo's default contact time constant
    (20 ms) is ten steps. Torque limits cap acceleration near 4 m/s^2, below what would lift
    the caster when braking.
  -->
  <option timestep="0.002" integrator="Euler" cone="pyramidal"/>

  <default>
    <default class="pioneer">
      <geom group="2" contype="2" conaffinity="3" friction="0.3 0.005 0.0001" priority="1"
            rgba="0.70 0.10 0.08 1"/>
      <site group="4"/>
      <default class="pioneer_visual">
        <geom contype="0" conaffinity="0" mass="0"/>
      </default>
      <default class="wheel">
        <!-- the tyre meets walls and obstacles; the floor meets its contact ball (below) -->
        <geom type="cylinder" size="0.0975 0.0185" euler="90 0 0" mass="0.4" contype="2"
              conaffinity="2" rgba="0.12 0.12 0.12 1"/>
        <joint type="hinge" axis="0 1 0" armature="0.005" damping="0"/>
        <!--
          The tyre's floor contact: a ball of the wheel's radius touches the floor in one point,
          as a real tyre does. A cylinder touches it at two rim points 37 mm apart, which scrub
          when the robot turns (measured: 12 degrees short on a 90-degree turn in place).
          Invisible (alpha 0), massless, high friction; priority so its parameters win.
        -->
        <default class="tyre_contact">
          <geom type="sphere" size="0.0975" euler="0 0 0" mass="0" contype="1" conaffinity="0"
                condim="3" friction="1.0 0.005 0.0001" priority="2" rgba="0 0 0 0"/>
        </default>
      </default>
      <default class="bumper_panel">
        <geom type="box" contype="2" conaffinity="2" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="bumper_site">
        <site type="box" rgba="0.9 0.9 0.1 0.3"/>
      </default>
      <default class="sonar">
        <site type="cylinder" size="0.02 0.006" rgba="0.85 0.75 0.30 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="pioneer" pos="0 0 0" childclass="pioneer">
      <freejoint name="pioneer_root"/>
      <!-- the mass sits behind the axle so that the caster always carries load -->
      <inertial pos="-0.09 0 0.10" mass="8.2" diaginertia="0.077 0.125 0.171"/>

      <geom name="chassis" type="box" pos="-0.025 0 0.115" size="0.155 0.13 0.06"/>
      <geom name="deck" class="pioneer_visual" type="ellipsoid" pos="-0.0275 0 0.202"
            size="0.232 0.182 0.015" rgba="0.15 0.15 0.15 1"/>
      <geom name="sonar_ring" class="pioneer_visual" type="box" pos="0.135 0 0.15"
            size="0.02 0.11 0.022" rgba="0.2 0.2 0.2 1"/>
      <!-- a caster that swivels freely is modelled as a frictionless ball -->
      <geom name="caster" type="sphere" size="0.035" pos="-0.19 0 0.035" contype="1"
            conaffinity="0" condim="1" friction="0 0 0" priority="2" rgba="0.3 0.3 0.3 1"/>

      <site name="sonar0" class="sonar" pos="0.069 0.136 0.15" zaxis="0 1 0"/>
      <site name="sonar1" class="sonar" pos="0.114 0.119 0.15" zaxis="0.642788 0.766044 0"/>
      <site name="sonar2" class="sonar" pos="0.148 0.078 0.15" zaxis="0.866025 0.5 0"/>
      <site name="sonar3" class="sonar" pos="0.166 0.027 0.15" zaxis="0.984808 0.173648 0"/>
      <site name="sonar4" class="sonar" pos="0.166 -0.027 0.15" zaxis="0.984808 -0.173648 0"/>
      <site name="sonar5" class="sonar" pos="0.148 -0.078 0.15" zaxis="0.866025 -0.5 0"/>
      <site name="sonar6" class="sonar" pos="0.114 -0.119 0.15" zaxis="0.642788 -0.766044 0"/>
      <site name="sonar7" class="sonar" pos="0.069 -0.136 0.15" zaxis="0 -1 0"/>

      <!--
        Bumper panels: chords of an ellipse around the chassis (front semi-axis 0.215 m, rear
        0.27 m, lateral 0.19 m), 2 cm thick, 4 to 11 cm above the floor; they stand outside the
        chassis so that they touch a wall first. Together they cover the arc between the
        tyres without a gap: front -61..-35.5, -35.5..-9.5, -9.5..9.5, 9.5..35.5, 35.5..61
        degrees (the rear mirrored); beyond 61 degrees the tyres stand out. The panels'
        nominal angles are the paper's; src/robots reports each panel's half width as the
        shorter arc from its nominal angle to an end, so its j-referents stay on the panel.
      -->
      <geom name="bumper_front_0_panel" class="bumper_panel" pos="0.1252 -0.1368 0.075" euler="0 0 -54.80" size="0.01 0.0445 0.035"/>
      <site name="bumper_front_0" class="bumper_site" pos="0.1252 -0.1368 0.075" euler="0 0 -54.80" size="0.02 0.0465 0.045"/>
      <geom name="bumper_front_1_panel" class="bumper_panel" pos="0.1804 -0.0727 0.075" euler="0 0 -27.62" size="0.01 0.0474 0.035"/>
      <site name="bumper_front_1" class="bumper_site" pos="0.1804 -0.0727 0.075" euler="0 0 -27.62" size="0.02 0.0494 0.045"/>
      <geom name="bumper_front_2_panel" class="bumper_panel" pos="0.2012 0.0000 0.075" euler="0 0 -0.00" size="0.01 0.0354 0.035"/>
      <site name="bumper_front_2" class="bumper_site" pos="0.2012 0.0000 0.075" euler="0 0 -0.00" size="0.02 0.0374 0.045"/>
      <geom name="bumper_front_3_panel" class="bumper_panel" pos="0.1804 0.0727 0.075" euler="0 0 27.62" size="0.01 0.0474 0.035"/>
      <site name="bumper_front_3" class="bumper_site" pos="0.1804 0.0727 0.075" euler="0 0 27.62" size="0.02 0.0494 0.045"/>
      <geom name="bumper_front_4_panel" class="bumper_panel" pos="0.1252 0.1368 0.075" euler="0 0 54.80" size="0.01 0.0445 0.035"/>
      <site name="bumper_front_4" class="bumper_site" pos="0.1252 0.1368 0.075" euler="0 0 54.80" size="0.02 0.0465 0.045"/>
      <geom name="bumper_rear_0_panel" class="bumper_panel" pos="-0.1397 0.1470 0.075" euler="0 0 114.53" size="0.01 0.0503 0.035"/>
      <site name="bumper_rear_0" class="bumper_site" pos="-0.1397 0.1470 0.075" euler="0 0 114.53" size="0.02 0.0523 0.045"/>
      <geom name="bumper_rear_1_panel" class="bumper_panel" pos="-0.2183 0.0834 0.075" euler="0 0 141.34" size="0.01 0.0585 0.035"/>
      <site name="bumper_rear_1" class="bumper_site" pos="-0.2183 0.0834 0.075" euler="0 0 141.34" size="0.02 0.0605 0.045"/>
      <geom name="bumper_rear_2_panel" class="bumper_panel" pos="-0.2527 0.0000 0.075" euler="0 0 -180.00" size="0.01 0.0440 0.035"/>
      <site name="bumper_rear_2" class="bumper_site" pos="-0.2527 0.0000 0.075" euler="0 0 -180.00" size="0.02 0.0460 0.045"/>
      <geom name="bumper_rear_3_panel" class="bumper_panel" pos="-0.2183 -0.0834 0.075" euler="0 0 -141.34" size="0.01 0.0585 0.035"/>
      <site name="bumper_rear_3" class="bumper_site" pos="-0.2183 -0.0834 0.075" euler="0 0 -141.34" size="0.02 0.0605 0.045"/>
      <geom name="bumper_rear_4_panel" class="bumper_panel" pos="-0.1397 -0.1470 0.075" euler="0 0 -114.53" size="0.01 0.0503 0.035"/>
      <site name="bumper_rear_4" class="bumper_site" pos="-0.1397 -0.1470 0.075" euler="0 0 -114.53" size="0.02 0.0523 0.045"/>

      <body name="left_wheel_link" pos="0 0.165 0.0975">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_tyre" class="wheel"/>
        <geom name="left_tyre_contact" class="tyre_contact"/>
      </body>
      <body name="right_wheel_link" pos="0 -0.165 0.0975">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_tyre" class="wheel"/>
        <geom name="right_tyre_contact" class="tyre_contact"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- ctrl: wheel speed in rad/s, 12.31 rad/s = 1.2 m/s; torque limited so that braking
         never lifts the caster -->
    <velocity name="left_wheel_motor" joint="left_wheel" kv="3" ctrllimited="true"
              ctrlrange="-12.31 12.31" forcelimited="true" forcerange="-1.8 1.8"/>
    <velocity name="right_wheel_motor" joint="right_wheel" kv="3" ctrllimited="true"
              ctrlrange="-12.31 12.31" forcelimited="true" forcerange="-1.8 1.8"/>
  </actuator>

  <sensor>
    <jointpos name="left_wheel_encoder" joint="left_wheel"/>
    <jointpos name="right_wheel_encoder" joint="right_wheel"/>
    <touch name="bumper_front_0_touch" site="bumper_front_0"/>
    <touch name="bumper_front_1_touch" site="bumper_front_1"/>
    <touch name="bumper_front_2_touch" site="bumper_front_2"/>
    <touch name="bumper_front_3_touch" site="bumper_front_3"/>
    <touch name="bumper_front_4_touch" site="bumper_front_4"/>
    <touch name="bumper_rear_0_touch" site="bumper_rear_0"/>
    <touch name="bumper_rear_1_touch" site="bumper_rear_1"/>
    <touch name="bumper_rear_2_touch" site="bumper_rear_2"/>
    <touch name="bumper_rear_3_touch" site="bumper_rear_3"/>
    <touch name="bumper_rear_4_touch" site="bumper_rear_4"/>
  </sensor>
</mujoco>
