# fault_crack_growth: a breathing crack at mid-span growing over two seconds.
format: rotor_sim_ros/scenario/1
name: fault_crack_growth
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance, with a transverse crack in the mid-span
  shaft element (element 15, nodes 15-16, 215.9 mm diameter). Its stiffness loss grows
  linearly from nothing at t = 0.2 s to that of a crack 86 mm deep (40 % of the diameter) at
  t = 2.2 s. Gravity bends the rotor, so the crack breathes once per revolution (Mayes' law):
  2X and 3X grow with the loss and the 1X vector moves (docs/faults.md).
model: compressor8_tpb
duration: 2.5
faults:
  - name: midspan_crack
    kind: crack
    element: 15
    depth: 0.0864
    angle_deg: 0.0
    growth: ramp
    onset: 0.2
    duration: 2.0
events: []
