# case2_32x_tpb: paper CASE 2 unbalance (32x API) on tilting-pad bearings without dampers.
format: rotor_sim_ros/scenario/1
name: case2_32x_tpb
description: >-
  Paper Sec. VI CASE 2 without squeeze-film dampers: the unbalance steps to 32 times the API
  level, 6.56e-2 kg·m in all: 3.28e-2 kg·m at each of disks #4 and #5 (nodes 13 and 17), in
  phase. The paper reports that this run stopped because the shaft touched the bearing pads,
  which is why it added the dampers; this scenario is expected to end in contact (within
  about 20 ms of the step here). The paper does not state when the unbalance was applied:
  here the run starts from the static equilibrium with the API unbalance and the step comes
  at t = 0.2 s.
model: compressor8_tpb
duration: 1.0
events:
  - time: 0.2
    name: impeller_loss
    set_unbalance:
      - {node: 13, magnitude: 3.28e-2, phase_deg: 0.0}
      - {node: 17, magnitude: 3.28e-2, phase_deg: 0.0}
