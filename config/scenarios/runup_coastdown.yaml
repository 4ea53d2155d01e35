format: rotor_sim_ros/scenario/1
name: runup_coastdown
description: >-
  Start-up and trip of the compressor, not in the paper: 1 s at slow roll (300 rpm, where the
  static-equilibrium film under the loaded pads is 29.5 um, 0.19 of the pad clearance), a
  run-up at 100 rad/s^2 (955 rpm/s) to the 8000 rpm operating speed through the first
  critical speeds near 2800 rpm, 1 s at speed, then a trip: the rotor coasts down with a
  windage law dOmega/dt = -k Omega^2 (k = 1e-3 1/rad: -702 rad/s^2 at 8000 rpm, -86 rad/s^2 at
  2800 rpm) to 1000 rpm, reached 8.4 s after the trip. API unbalance of the model throughout.
model: compressor8_tpb
duration: 19.0
start:
  speed_rpm: 300.0
events:
  - time: 1.0
    name: runup
    set_speed:
      speed_rpm: 8000.0
      rate: 100.0
  - time: 10.1
    name: trip
    coast_down:
      speed_rpm: 1000.0
      windage: 1.0e-3
