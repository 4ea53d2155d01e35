format: rotor_sim_ros/scenario/1
name: fault_oil_whip
description: >-
  Oil whirl and whip of the Jeffcott rotor on plain bearings (jeffcott_plain): 1 s at
  5400 rpm (90 Hz, below the stability threshold near 6060 rpm), then a run-up at 20 rad/s^2
  (191 rpm/s) to 8400 rpm (140 Hz, three times the first forward critical speed near 47 Hz)
  and 2 s there. Past the threshold the rotor's first forward mode turns unstable: a forward
  subsynchronous whirl at about 0.48X grows into a limit cycle that stays at the first
  critical's frequency (whip) while the speed rises. No fault is added: the machine is
  healthy, its bearings are wrongly designed for this speed (too lightly loaded).
model: jeffcott_plain
duration: 18.7
start:
  speed_rpm: 5400.0
events:
  - time: 1.0
    name: runup
    set_speed:
      speed_rpm: 8400.0
      rate: 20.0
