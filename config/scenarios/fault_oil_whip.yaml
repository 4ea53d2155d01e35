format: rotor_sim_ros/scenario/1
name: fault_oil_whip
description: >-
  Oil whip of the Jeffcott rotor on plain bearings (jeffcott_plain), a healthy machine whose
  bearings are unstable at its speed: 0.5 s at 3900 rpm (65 Hz), a run-up at 20 rad/s^2
  (191 rpm/s) towards 5100 rpm through the stability threshold at 4233 rpm, where the
  log decrement of the first forward mode crosses zero, and a trip at 5.5 s (near 4850 rpm)
  with a windage coast-down (dOmega/dt = -k Omega^2, k = 1e-3 1/rad) to 3600 rpm. The start
  leaves a decaying whirl of the first forward mode at the first critical's frequency
  (32 Hz, 0.45X at the threshold); past the threshold it grows, locked at that frequency
  while the speed rises (whip), and dies out again once the coast-down has passed the
  threshold.
model: jeffcott_plain
duration: 8.0
start:
  speed_rpm: 3900.0
events:
  - time: 0.5
    name: runup
    set_speed:
      speed_rpm: 5100.0
      rate: 20.0
  - time: 5.5
    name: trip
    coast_down:
      speed_rpm: 3600.0
      windage: 1.0e-3
