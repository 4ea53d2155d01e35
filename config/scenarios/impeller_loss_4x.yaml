# impeller_loss_4x: a moderate unbalance step (4x API) whose films stay open; accuracy checks.
format: rotor_sim_ros/scenario/1
name: impeller_loss_4x
description: >-
  Not a case of the paper: compressor8_tpb at 837.76 rad/s, starting from the static
  equilibrium with the API unbalance (2.05e-3 kg·m in all, half at each of nodes 13 and 17);
  at t = 0.1 s the unbalance steps to 4 times that, 4.1e-3 kg·m at each node, in phase.
  The step is small enough for every film to stay open, so the run is smooth and is used
  for accuracy checks (time-step halving, method comparisons).
model: compressor8_tpb
duration: 0.5
events:
  - time: 0.1
    name: impeller_loss
    set_unbalance:
      - {node: 13, magnitude: 4.1e-3, phase_deg: 0.0}
      - {node: 17, magnitude: 4.1e-3, phase_deg: 0.0}
