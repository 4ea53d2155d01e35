# fault_sfd_starvation: the dampers' common oil supply failing.
format: rotor_sim_ros/scenario/1
name: fault_sfd_starvation
description: >-
  compressor8_tpb_sfd at 8000 rpm with eight times the API unbalance (8.2e-3 kg·m at each of
  disks #4 and #5). The run starts with the housings at their damper centres; they settle
  near the dampers' bottom in 0.3 s. From t = 0.4 s the dampers' common supply starves (a
  failing pump, a clogged filter): air enters both films, to a gas volume fraction of 0.8 at
  t = 1.4 s (a ramp). The bubbly films carry a fifth of their viscous force: the housings
  move more and the probes' 1X grows by two fifths (docs/faults.md).
model: compressor8_tpb_sfd
duration: 1.6
unbalance:
  - {node: 13, magnitude: 8.2e-3, phase_deg: 0.0}
  - {node: 17, magnitude: 8.2e-3, phase_deg: 0.0}
faults:
  - name: left_starved
    kind: oil_starvation
    support: left
    gas_fraction: 0.8
    growth: ramp
    onset: 0.4
    duration: 1.0
  - name: right_starved
    kind: oil_starvation
    support: right
    gas_fraction: 0.8
    growth: ramp
    onset: 0.4
    duration: 1.0
events: []
