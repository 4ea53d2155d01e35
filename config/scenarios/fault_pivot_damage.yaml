# fault_pivot_damage: the pivot of a loaded pad of the left bearing losing its stiffness.
format: rotor_sim_ros/scenario/1
name: fault_pivot_damage
description: >-
  compressor8_tpb at 8000 rpm and its API unbalance. From t = 0.2 s the pivot of pad 3 of the
  left bearing (pivot at 225°, loaded) loses stiffness (a fretted or yielded pivot), to 10 %
  of its 8.756e8 N/m at t = 1.2 s (a ramp). The soft pivot in series with the pad's film takes
  the bearing's damping down by almost half and makes it cross-coupled: the pad sinks on its
  pivot, the journal follows, and the left probes' 1X more than triples (docs/faults.md).
model: compressor8_tpb
duration: 1.5
faults:
  - name: soft_pivot
    kind: pivot_damage
    support: left
    pad: 3
    stiffness_loss: 0.9
    growth: ramp
    onset: 0.2
    duration: 1.0
events: []
