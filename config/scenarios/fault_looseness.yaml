# fault_looseness: the compressor's left bearing pedestal working loose, from 0.3 s.
format: rotor_sim_ros/scenario/1
name: fault_looseness
description: >-
  compressor8_tpb at 5000 rpm with sixteen times the API unbalance (1.64e-2 kg·m at each of
  disks #4 and #5, in phase). The left bearing's pedestal (100 kg with the bearing's housing)
  is bolted tight on a 4e8 N/m mount until t = 0.3 s, when its hold-down bolts let go: a
  radial gap of 200 µm opens, inside which a worn 3.6e7 N/m grout holds it, and the mount's
  full stiffness with 2e4 N·s/m of impact damping acts again once the gap closes. The grout
  alone carries 7.2 kN across the gap against the 7.3 kN of the bearing's load and the
  pedestal's weight, so the pedestal rests on the bottom of its gap, and the unbalance force
  lifts it off once a turn, alternately higher and lower (a period of two turns): running at 1.6 times the first critical speed (3130 rpm on
  rigid pedestals), the loose pedestal adds a ½X whirl of a third of 1X, harmonics of ½X and
  a flattened orbit (docs/faults.md).
model: compressor8_tpb
duration: 1.5
start:
  speed_rpm: 5000.0
unbalance:
  - {node: 13, magnitude: 1.64e-2, phase_deg: 0.0}
  - {node: 17, magnitude: 1.64e-2, phase_deg: 0.0}
faults:
  - name: left_pedestal
    kind: looseness
    support: left
    clearance: 2.0e-4
    stiffness: 4.0e+8
    damping: 2.0e+4
    mass: 100.0
    inner_stiffness: 3.6e+7
    direction: radial
    growth: step
    onset: 0.3
events: []
