# residual_unbalance: a balanced machine in service, the simulator's default scenario.
format: rotor_sim_ros/scenario/1
name: residual_unbalance
description: >-
  A well-balanced rotor at its own speed: every disk carries a residual unbalance within the
  API 617 allowance U = 6350 W/N g·mm (W: the rotor weight the disk carries, in proportion to
  its mass; N: the speed in rpm), at 50-100 % of it and at a random phase drawn from the seed
  (docs/model_files.md). With the phases scattered the left and right probes of a symmetric
  rotor no longer read the same, as on a real machine. No events; it names no model, so it
  runs on whichever model is chosen (the simulator's default: compressor8_tpb).
duration: 1.0
residual_unbalance:
  seed: 617
  fraction: 1.0
events: []
