# case2_32x_sfd: paper Sec. VI CASE 2 (Table 5 case 4), 32x API unbalance, bearings in dampers.
format: rotor_sim_ros/scenario/1
name: case2_32x_sfd
description: >-
  Paper Sec. VI CASE 2 / Table 5 case 4, tilting-pad bearings in the Table 2 squeeze-film
  dampers: the unbalance steps to 32 times the API level, 6.56e-2 kg·m in all: 3.28e-2 kg·m
  at each of disks #4 and #5 (nodes 13 and 17), in phase (the paper's magnitudes are totals
  over the two disks). The paper reports no touching of shaft, pads or dampers, a steady
  state about 0.15 s after the step, synchronous shaft response (Fig. 17 at 0.5 s), housing
  orbits displaced downwards by the housing weight and not near the damper bottom
  (Fig. 19), and super-synchronous components in the bearing and damper forces
  (Figs. 20-24). The paper does not state when the unbalance was applied: here the run
  starts from the static equilibrium with the API unbalance and the step comes at t = 0.2 s
  (if the paper's step was at t = 0, its 0.5 s snapshot is 0.7 s here). Unlike the paper,
  with this reconstructed rotor an upper pad's leading edge touches the journal within a
  few revolutions of the step, in every form of the bearing model tried
  (docs/paper_reproduction.md).
model: compressor8_tpb_sfd
duration: 1.0
events:
  - time: 0.2
    name: impeller_loss
    set_unbalance:
      - {node: 13, magnitude: 3.28e-2, phase_deg: 0.0}
      - {node: 17, magnitude: 3.28e-2, phase_deg: 0.0}
