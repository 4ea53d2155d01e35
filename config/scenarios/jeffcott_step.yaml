# jeffcott_step: the small jeffcott rotor with a fourfold unbalance step.
format: rotor_sim_ros/scenario/1
name: jeffcott_step
description: >-
  Not a case of the paper: the jeffcott model at 3000 rpm, starting from the static
  equilibrium with 2e-4 kg·m at the disk (node 4); at t = 0.5 s the unbalance steps to
  four times that, 8e-4 kg·m, same phase. A quick run for demonstrations and tests.
model: jeffcott
duration: 1.0
events:
  - time: 0.5
    name: unbalance_step
    set_unbalance:
      - {node: 4, magnitude: 8.0e-4, phase_deg: 0.0}
