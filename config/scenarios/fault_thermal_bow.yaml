# fault_thermal_bow: a hot spot bowing the rotor, growing and turning slowly.
format: rotor_sim_ros/scenario/1
name: fault_thermal_bow
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance. From t = 0.1 s the rotor bows between
  its bearings (nodes 4 and 26) towards a hot spot: 30 µm at mid-span at full size, growing
  with a time constant of 0.5 s (shortened for a demonstration: thermal bows take minutes) and
  turning slowly around the rotor at 0.5 rad/s as the hot spot moves (a Morton-type bow).
  The 1X vector grows and turns: a spiral on a polar plot (docs/faults.md).
model: compressor8_tpb
duration: 3.0
faults:
  - name: hot_spot_bow
    kind: thermal_bow
    span: [4, 26]
    amplitude: 3.0e-5
    time_constant: 0.5
    drift: 0.5
    onset: 0.1
events: []
