# contact_jeffcott: forces a film contact quickly, for the simulator node's failure tests.
format: rotor_sim_ros/scenario/1
name: contact_jeffcott
description: >-
  The jeffcott model at its normal unbalance (2e-4 kg·m at the disk) until t = 0.3 s, then a
  hundredfold unbalance (0.02 kg·m, a 1.3 mm mass eccentricity on the 15 kg disk, against a
  50 µm pad clearance): a pad film closes within about 0.1 s (t ≈ 0.39 s with the fast
  method at its default step).
model: jeffcott
duration: 1.0
events:
  - time: 0.3
    name: blade_loss
    set_unbalance:
      - {node: 4, magnitude: 0.02, phase_deg: 0.0}
