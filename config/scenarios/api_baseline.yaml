# api_baseline: the compressor at the API 617 unbalance, no events.
format: rotor_sim_ros/scenario/1
name: api_baseline
description: >-
  compressor8_tpb (tilting-pad bearings, no dampers) at 837.76 rad/s with the model's
  Table 4 unbalance, 2.05e-3 kg·m at each of disks #4 and #5 (nodes 13 and 17), in phase,
  starting from the static equilibrium under gravity. The paper's Table 4 lists a final
  time of 0.1 s for this run; we run 1.0 s so that the start-up transient decays.
model: compressor8_tpb
duration: 1.0
events: []
