# jeffcott_linear: the jeffcott rotor on linear (constant-coefficient) supports.
# All SI; node indices are 0-based. Schema: docs/model_files.md.
format: rotor_sim_ros/model/1
name: jeffcott_linear
description: >-
  The rotor of the jeffcott model (uniform steel shaft 0.8 m, 40 mm, 8 elements, 15 kg
  central thin disk at node 4) on two isotropic linear supports at nodes 0 and 8:
  k = 2e7 N/m and c = 2e3 N·s/m in x and y, no cross-coupling. Running speed 3000 rpm.
  The first undamped critical speed (non-rotating) is approximately 350 rad/s (55.8 Hz,
  3346 rpm), a little below the pinned-pinned value of 362 rad/s because the supports
  are about 8 times stiffer than the shaft. A linear reference for the nonlinear model.
rotor:
  material: {E: 2.11e+11, G: 8.12e+10, rho: 7810.0}  # Pa, Pa, kg/m³
  shear_coefficient: cowper
  nodes_z: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
  elements:
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
  disks:
    - {name: disk, node: 4, m: 15.0, Id: 0.04959375, Ip: 0.0991875}
  damping: {kind: none}
supports:
  - name: left
    node: 0
    type: linear
    coefficients: &coefficients
      {kxx: 2.0e+7, kxy: 0.0, kyx: 0.0, kyy: 2.0e+7, cxx: 2.0e+3, cxy: 0.0, cyx: 0.0, cyy: 2.0e+3}
  - name: right
    node: 8
    type: linear
    coefficients: *coefficients
operating:
  speed_rpm: 3000.0
  gravity: 9.80665
unbalance:
  - {node: 4, magnitude: 2.0e-4, phase_deg: 0.0}
outputs:
  record_nodes: [4]                # the disk
integration:
  dt: 1.0e-5
  contact_threshold: 0.0
  on_contact: continue          # a closed film goes into solid contact (integration.contact) and the run goes on
sensor_noise: 0.0
