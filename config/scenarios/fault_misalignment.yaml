# fault_misalignment: the coupling to the driver growing out of line over a second.
format: rotor_sim_ros/scenario/1
name: fault_misalignment
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance, with a flexible disc coupling to the
  driver at the left shaft end (node 0; lateral stiffness 5e7 N/m, angular 1e4 N·m/rad). From
  t = 0.2 s the driver's shaft end moves out of line, to 0.2 mm below the bearing line at
  t = 1.2 s (a ramp). The static pull moves the shaft centreline and shifts the load between
  the bearings; the coupling's rotating forces add 2X (and some 1X) growing with the offset
  (docs/faults.md).
model: compressor8_tpb
duration: 1.5
faults:
  - name: coupling
    kind: misalignment
    coupling_node: 0
    lateral_stiffness: 5.0e+7
    angular_stiffness: 1.0e+4
    offset: [0.0, -2.0e-4]
    growth: ramp
    onset: 0.2
    duration: 1.0
events: []
