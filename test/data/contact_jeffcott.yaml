# contact_jeffcott: forces a film contact quickly, for the simulator node's failure tests.
format: rotor_sim_ros/scenario/1
name: contact_jeffcott
description: >-
  The jeffcott model with a pad contact threshold of 25 µm (half the pad clearance) at its
  normal unbalance (2e-4 kg·m at the disk) until t = 0.3 s, then a hundredfold unbalance
  (0.02 kg·m, a 1.3 mm mass eccentricity on the 15 kg disk): a pad film reaches the
  threshold 3.4 ms later (t = 0.30345 s with RK4 at 1 µs, 0.30337 s with the fast method).
  The films themselves stay open (RK4: smallest 20.8 µm by 0.4 s).
model: jeffcott_contact.yaml
duration: 1.0
events:
  - time: 0.3
    name: blade_loss
    set_unbalance:
      - {node: 4, magnitude: 0.02, phase_deg: 0.0}
