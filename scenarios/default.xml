<?xml version="1.0" encoding="UTF-8"?>
<!--
  The default scenario of `cera run`: the office world, the curiosity model, 300 s, lockstep.

  SCENARIO SCHEMA. Every setting is an attribute of an element, and its parameter path is
  element.attribute (nested elements joined by dots): `cera run --set PATH=VALUE` and sweeps set
  any of them by that path. Every attribute is optional unless marked REQUIRED; the value shown
  is the default. Unknown elements or attributes, malformed values, a missing world file or an
  unknown model are errors "FILE:LINE: what was expected" (exit code 2). Relative paths resolve
  against this file's folder. An episode's scenario.xml is this file resolved: every default
  written out, paths absolute.

  <scenario name="FILE NAME">                     scenario.name: names the output folder
                                                    results/<name>-<model>-seed<N>/; default:
                                                    the file's name without .xml
    <world mjcf="FILE"/>                          REQUIRED, one of: world.mjcf (an MJCF world
    <world map="FILE"/>                             that includes the robot), world.map (a ROS
                                                    map_server YAML floor plan) or world.generate
    <world>                                         (a seeded building, made when the episode
      <generate width_m="20" height_m="15"          starts and written into its folder as
                seed="1" speckle="0"/>              building.yaml and building.png; width_m,
    </world>                                        height_m in [8, 200]; speckle in [0, 1] adds
                                                    specks, ragged walls and gaps as in SLAM maps;
                                                    `cera world generate` writes the same files)
    <start x="" y="" theta="" random="false" clearance_m="0.5"/>
                                                  start.x, start.y (metres, world frame),
                                                    start.theta (radians): each one not given is
                                                    the world's default start's (so theta alone
                                                    turns the robot where it stands).
                                                    start.random: draw x, y and theta uniformly
                                                    from the free space reachable from that pose,
                                                    at least start.clearance_m from every wall,
                                                    with the episode's seeded generator; the
                                                    episode's scenario.xml gives the pose drawn
    <robot>
      <sonar enabled="true" rays_per_cone="5" cone_aperture_deg="30" min_range_m="0.1"
             max_range_m="5" period_ms="40" specular_loss="false" max_incidence_deg="22.5"/>
      <bumper press_threshold_n="1"/>
      <motor max_speed_mps="1.2" max_turn_rate_radps="5.2"/>
    </robot>
    <noise>
      <sonar range_sd_m="0" bias_m="0" dropout_probability="0"
             spurious_max_range_probability="0" dead="" stuck=""/>
                                                  dead, stuck: transducer indexes 0..7,
                                                    separated by spaces ("" or "none": none)
      <bumper dead_panels=""/>                    panel indexes 0..9 (0..4 front, 5..9 rear)
      <odometry left_scale_error="0" right_scale_error="0" slip_sd_per_sqrt_rad="0"/>
                                                  scale errors in (-1, 1): a fraction of the
                                                    wheel's radius; slip in [0, 1]
    </noise>
    <model name="curiosity" period_ms="100">      model.name: see `cera models`; model.period_ms:
                                                    how often the core layer runs the model
      <params NAME="NUMBER" .../>                 model.params.NAME: the model's own parameters
                                                    (a parameter the model does not know is an error)
    </model>
    <cranium workers="1"/>                        CRANIUM worker threads (0: the runner's thread;
                                                    fast and realtime need at least 1)
    <run duration_s="300" mode="lockstep" seed="1" cycle_period_ms="10" realtime_factor="1"
         watchdog_ms="10000"/>
                                                  mode: lockstep (deterministic: CERA runs every
                                                    cycle_period_ms of simulated time and the
                                                    physics waits for it), fast (free running,
                                                    unpaced) or realtime (paced to the wall clock
                                                    times realtime_factor); cycle_period_ms: a
                                                    multiple of the physics timestep (2 ms);
                                                    watchdog_ms: a CERA cycle running longer than
                                                    this (wall clock) ends the episode as
                                                    model_hung (0: no watchdog)
    <video enabled="true" width="640" height="480" fps="30"/>
                                                  width, height: even; fps: frames per simulated
                                                    second
    <trace level="standard" format="jsonl.zst"/>  level: none, commands (wins, commands, errors),
                                                    standard (all but activation dumps) or full;
                                                    format: jsonl.zst (zstd frames) or jsonl
                                                    (plain), each with trace.index.json
    <events>                                      SCRIPTED EVENTS, any number, each at at_s
                                                    (REQUIRED; simulated seconds, whole ms), run
                                                    before the physics step at that time senses;
                                                    events at one time run in file order. Each
                                                    writes a trace line {"ws":"episode",
                                                    "ev":"scripted","do":ELEMENT,...}.
      <set at_s="" path="" value=""/>             path REQUIRED: a noise.* parameter (as above)
                                                    or model.params.NAME; value REQUIRED, as that
                                                    parameter takes it. A model parameter reaches
                                                    the model at its next core step: the model is
                                                    built again with it (its state starts afresh)
      <kill_sonar at_s="" index=""/>              transducer 0..7 never echoes (noise.sonar.dead)
      <stick_sonar at_s="" index=""/>             transducer repeats its last reading (stuck)
      <revive_sonar at_s="" index=""/>            transducer neither dead nor stuck any more
      <kill_bumper at_s="" index=""/>             panel 0..9 never pressed (dead_panels)
      <revive_bumper at_s="" index=""/>
      <drop_obstacle at_s="" index="" x="" y="" theta="0"/>
                                                  spare obstacle INDEX (the worlds carry
                                                    obstacle0..3, parked under the floor) stands
                                                    at (x, y, theta), world frame
      <park_obstacle at_s="" index=""/>           and goes back under the floor
      <push at_s="" fx="" fy="" duration_ms=""/>  a horizontal world-frame force (N) on the
                                                    chassis for duration_ms
    </events>
    <expectations>                                CHECKED AT THE END, any number. A completed
                                                    episode with one failing ends with status
                                                    failed_expectations (exit code 4);
                                                    metrics.json "expectations" lists each with
                                                    what was measured, the bound, passed, and the
                                                    margin (negative: failed by that much)
      <metric path="" min="" max=""/>             path REQUIRED: a number of metrics.json by its
                                                    dotted path (bumper_events, coverage_final,
                                                    reflex_latency_ms.max, counts.mismatch_percepts,
                                                    counts.physical.evicted, ...); min and/or max
      <coverage at_least="" by_s=""/>             at_least REQUIRED, in [0, 1]; by_s: the
                                                    coverage sampled at that time (default: the end)
      <bump_reflex within_ms="20" after_s="0" before_s=""/>
                                                  every bumper press in [after_s, before_s) (at
                                                    least one) answered by a reflex command within
                                                    within_ms of simulated time (presses in the
                                                    last within_ms of the episode are not counted)
      <post type="" signal="" ws="" by="" after_s="0" within_s=""/>
                                                  a workspace post of item type TYPE and/or
                                                    signal match|mismatch|novelty (in ws physical
                                                    or mission, by the processor named BY, e.g.
                                                    sonar_predictor_3; any if not given) at most within_s
                                                    after after_s (default: before the end); needs
                                                    trace level standard or full
    </expectations>
  </scenario>
-->
<scenario name="default">
  <world mjcf="../models/mjcf/worlds/office.xml"/>
  <model name="curiosity"/>
  <run duration_s="300" mode="lockstep" seed="1"/>
</scenario>
