# fault_pad_wear: a loaded pad of the left bearing wearing down.
format: rotor_sim_ros/scenario/1
name: fault_pad_wear
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance. From t = 0.2 s pad 3 of the left bearing
  (pivot at 225°, one of the two pads carrying the weight) wears down uniformly, to 76 µm
  (half the pad clearance) at t = 1.2 s (a ramp; real wear takes months): the pad's clearance
  and its assembled clearance grow by the wear. The journal sinks towards the worn pad, the
  bearing's stiffness and damping fall by a quarter and turn cross-coupled, and the left
  probes' 1X grows (docs/faults.md).
model: compressor8_tpb
duration: 1.5
faults:
  - name: worn_pad
    kind: pad_wear
    support: left
    pad: 3
    depth: 7.6e-5
    growth: ramp
    onset: 0.2
    duration: 1.0
events: []
