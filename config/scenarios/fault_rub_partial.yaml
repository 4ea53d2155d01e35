# fault_rub_partial: a mid-span seal rub on one side of the compressor, from 0.2 s.
format: rotor_sim_ros/scenario/1
name: fault_rub_partial
description: >-
  compressor8_tpb at 8000 rpm with four times the API unbalance (4.1e-3 kg·m at each of disks
  #4 and #5). At t = 0.2 s the balance-piston seal at mid-span (node 15, between the two
  impeller groups) starts to rub: its ring (radial clearance 100 µm, contact stiffness
  3e8 N/m, damping 500 N·s/m, friction 0.2) sits 30 µm below the bearing line while the shaft
  sags 122 µm there, so the orbit touches the ring's bottom once per revolution, for about a
  fifth of the time. Running at 2.6 times the first critical speed (3130 rpm), the partial rub
  adds ½X and ⅓X components and harmonics of 1X (docs/faults.md).
model: compressor8_tpb
duration: 1.0
unbalance:
  - {node: 13, magnitude: 4.1e-3, phase_deg: 0.0}
  - {node: 17, magnitude: 4.1e-3, phase_deg: 0.0}
faults:
  - name: seal_rub
    kind: rub
    node: 15
    clearance: 1.0e-4
    stiffness: 3.0e+8
    damping: 500.0
    friction: 0.2
    offset: [0.0, -3.0e-5]
    onset: 0.2
events: []
