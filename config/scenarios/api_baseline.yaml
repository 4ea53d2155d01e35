# api_baseline: the model's own (API 617) unbalance, no events; runs on any model.
format: rotor_sim_ros/scenario/1
name: api_baseline
description: >-
  The model at its own speed and unbalance (for the compressors: 837.76 rad/s and the
  Table 4 unbalance, 2.05e-3 kg·m in all, half at each of disks #4 and #5, nodes 13 and 17,
  in phase), starting from the static equilibrium under gravity, no events. It names no
  model, so it runs on whichever model is chosen. The paper's Table 4 lists a final time of
  0.1 s; we run 1.0 s so that the start-up transient decays.
duration: 1.0
events: []
