# case1_16x: paper Sec. VI CASE 1 (Table 5 case 3), 16x API unbalance on tilting-pad bearings.
format: rotor_sim_ros/scenario/1
name: case1_16x
description: >-
  Paper Sec. VI CASE 1 / Table 5 case 3, tilting-pad bearings only: 3.0 s at the API
  unbalance (2.05e-3 kg·m in all, half at each of disks #4 and #5), then at t = 3.0 s a
  sudden partial impeller loss raises it to 16 times that, 3.28e-2 kg·m in all: 1.64e-2 kg·m
  at each of nodes 13 and 17, in phase (the paper's magnitudes are totals over the two disks,
  docs/model_files.md). The paper reports no synchronous steady state, strongly nonlinear
  multi-circle orbits with sub- and super-synchronous peaks (Figs. 11-16, 7-9 s), no
  shaft-pad touching, and at least 7 s to settle. Times are the paper's. In the paper's form
  of the bearing (no pad weight, cavitation without re-formation) this reconstruction runs
  through, close to the contact boundary; with the shipped bearing options (pad weight, re-forming films) an upper pad's
  leading edge touches the journal tens of milliseconds after the step
  (docs/paper_reproduction.md).
model: compressor8_tpb
duration: 9.0
events:
  - time: 3.0
    name: impeller_loss
    set_unbalance:
      - {node: 13, magnitude: 1.64e-2, phase_deg: 0.0}
      - {node: 17, magnitude: 1.64e-2, phase_deg: 0.0}
