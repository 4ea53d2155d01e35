format: rotor_sim_ros/scenario/1
name: fault_sfd_jump
description: >-
  The squeeze-film damper's jump on jeffcott_sfd, a healthy but badly designed machine: its
  dampers, on centering springs that hold the housings at 0.44 of the clearance, stiffen as
  the large unbalance fills them, and the response curve bends over. 0.5 s at 1800 rpm, a
  run-up at 30 rad/s^2 (286 rpm/s) to 3400 rpm through the first critical near 2100 rpm:
  the orbit grows with the speed, stays large into the bistable band (about 2460 to
  2640 rpm) and jumps down beyond it. A trip at 6.3 s with a windage coast-down
  (dOmega/dt = -k Omega^2, k = 4e-4 1/rad: -28 rad/s^2 at 2550 rpm) to 1800 rpm: through
  the band the orbit stays small and jumps up below it. Two orbits at one speed: the
  run-up's and the coast-down's.
model: jeffcott_sfd
duration: 12.6
start:
  speed_rpm: 1800.0
events:
  - time: 0.5
    name: runup
    set_speed:
      speed_rpm: 3400.0
      rate: 30.0
  - time: 6.3
    name: trip
    coast_down:
      speed_rpm: 1800.0
      windage: 4.0e-4
