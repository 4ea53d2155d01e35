# fault_rub_full: a full annular rub at the mid-span seal with high friction: backward whirl.
format: rotor_sim_ros/scenario/1
name: fault_rub_full
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance. At t = 0.1 s the mid-span seal (node 15)
  closes round the shaft: its ring sits on the shaft's static position with a radial
  clearance of only 3 µm (contact stiffness 1e8 N/m, damping 500 N·s/m, friction 0.4), so the
  shaft rubs all round. The friction drives the rubbing shaft into backward whirl at a
  subsynchronous frequency (dry whirl), the orbit grows until the pads' leading edges touch
  the journal and the films and the pads' linings carry it (contact as a state). Slow: the
  contacts need steps of a few µs (about 100 s of computing per simulated second).
model: compressor8_tpb
duration: 0.8
faults:
  - name: seal_rub
    kind: rub
    node: 15
    clearance: 3.0e-6
    stiffness: 1.0e+8
    damping: 500.0
    friction: 0.4
    offset: [0.0, -1.219e-4]
    onset: 0.1
events: []
