# seal_rub_jeffcott: the jeffcott model with a partial seal rub at the disk from t = 0.05 s (tests).
format: rotor_sim_ros/scenario/1
name: seal_rub_jeffcott
description: >-
  The jeffcott model (unbalance 2e-4 kg·m at the disk) with a seal ring at the disk (node 4)
  of 50 µm radial clearance. The disk sits at (2.3, −87.2) µm in its static equilibrium and
  its unbalance orbit has a radius of about 46 µm; the ring's centre is 20 µm above that,
  at (2.3, −67.2) µm, so the disk is 30 µm clear of the ring at t = 0 and its orbit crosses
  the lower part of the ring's circle (a partial rub). The ring engages at t = 0.05 s (a step
  to full severity): from then on 11–23 % of the samples of every 0.05 s chunk are in
  contact, with normal forces of 25–90 N and a clearance overlap of up to 9 µm.
model: jeffcott
duration: 0.3
faults:
  - name: seal_rub
    kind: rub
    node: 4
    clearance: 5.0e-5
    stiffness: 1.0e+7
    damping: 100.0
    friction: 0.1
    offset: [2.3e-6, -6.72e-5]
    onset: 0.05
