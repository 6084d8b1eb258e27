<?xml version="1.0" encoding="UTF-8"?>
<!--
  Sonar noise ablation: range noise sd 0, 0.02, 0.05 and 0.1 m, for two cognitive models, seeds
  1 to 5 (4 x 2 x 5 = 40 episodes of 120 s). Run it with
      cera sweep scenarios/sweeps/sonar_noise.xml -j 2
  and find results/sweep-sonar_noise/ (summary.csv, aggregate.csv, plots, one folder per episode).

  SWEEP SCHEMA. Unknown elements or attributes, malformed values and values the base scenario
  does not accept are errors "FILE:LINE: what was expected" (exit code 2), before any episode
  runs. Relative paths resolve against this file's folder.

  <sweep name="FILE NAME">                        names the default folder results/sweep-<name>/;
                                                    default: the file's name without .xml
    <scenario file="FILE"/>                       REQUIRED: the base scenario (scenario schema:
                                                    scenarios/default.xml)
    <seeds values="1-10"/>                        REQUIRED: seeds and inclusive ranges separated
                                                    by commas ("1-3, 7, 10-12"), each once
    <set path="PATH" value="VALUE"/>              any number: a scenario parameter (path as in
                                                    `cera help` lists them) for every episode
    <vary path="PATH" values="V1, V2, ..."/>      any number: a parameter to vary, its values
                                                    separated by commas (a value may hold spaces:
                                                    noise.sonar.dead "0 3"); each value once
  </sweep>

  The grid is every combination of the varied values (a condition) times every seed: at most
  100000 episodes. Episode i (from 0) is the condition i / seeds (the first <vary> varies slowest,
  the last fastest) and seed number i % seeds; its folder is
  <i, zero-padded>_<path>=<value>..._seed<N>. run.seed is set by <seeds> only.
  A shard K/N of the sweep (cera sweep's shard option) runs the episodes with i % N == K - 1.
-->
<sweep name="sonar_noise">
  <scenario file="../default.xml"/>
  <seeds values="1-5"/>
  <set path="run.duration_s" value="120"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.02, 0.05, 0.1"/>
  <vary path="model.name" values="curiosity, frontier"/>
</sweep>
