# example: a small labelled data set on the jeffcott rotor (docs/sweep.md).
# rotor-sim sweep config/sweeps/example.yaml --out sweep_example/
# 3 step severities x 2 step locations x 2 speeds x 2 oil viscosities x 2 noise seeds = 48 runs
# of 0.8 s each (the step at 0.5 s): under a minute on two cores, about 110 MB of bags.
format: rotor_sim_ros/sweep/1
name: example
description: >-
  The jeffcott_step scenario (an unbalance step at t = 0.5 s, a sudden loss of balance such as
  a lost blade) at three severities and two shaft locations, at two running speeds and two oil
  viscosities of both bearings, with white probe noise of 0.2 µm RMS under two seeds.
  The largest step (80 times the model's unbalance) closes a film in most runs: they end in
  contact (or, where the fast method's step cannot follow the closing film, as failed).
model: jeffcott
scenario: jeffcott_step
run:
  duration: 0.8              # s of sim time per run: 0.3 s after the step
  method: rosw
  sample_rate: 10240.0       # Hz: passes up to 4.6 kHz, far above 2X (100 Hz)
set:
  model.sensor_noise: 2.0e-7   # m RMS on every probe
design:
  kind: grid
factors:
  - name: step_unbalance     # kg·m after the step (the model's is 2e-4 at node 4)
    path: scenario.events[0].set_unbalance[0].magnitude
    values: [4.0e-4, 1.6e-3, 1.6e-2]
  - name: step_node          # 0-based shaft node of the step: the disk, or a quarter span
    path: scenario.events[0].set_unbalance[0].node
    values: [4, 2]
  - name: speed_rpm          # rpm: the model file's operating.speed_rpm
    path: model.operating.speed_rpm
    values: [2500.0, 3000.0]
  - name: viscosity          # Pa·s of the oil in both bearings
    path: model.supports[*].bearing.viscosity
    values: [0.015, 0.02]
  - name: seed               # seed of the probe noise
    path: run.seed
    values: [0, 1]
