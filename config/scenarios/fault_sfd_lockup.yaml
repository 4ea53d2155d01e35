# fault_sfd_lockup: both squeeze-film dampers of the compressor locking up.
format: rotor_sim_ros/scenario/1
name: fault_sfd_lockup
description: >-
  compressor8_tpb_sfd at 8000 rpm with eight times the API unbalance (8.2e-3 kg·m at each of
  disks #4 and #5), so that the housings, which sit near the bottom of their dampers under
  the rotor's weight (480 µm below the centre of the 508 µm clearance), work in their films.
  The run starts with the housings at their damper centres; they settle in 0.3 s. From
  t = 0.4 s both dampers jam where the housings sit (dirt, a fretted anti-rotation pin): a
  lock of 1e10 N/m and 1e6 N·s/m at 480 µm below the damper centre, engaged in a ramp to
  t = 0.9 s. The bearings then run as if rigidly mounted with their housings offset, as on
  compressor8_tpb: the housings stop moving and the probes' 1X falls to that of the rotor
  without dampers (docs/faults.md).
model: compressor8_tpb_sfd
duration: 1.4
unbalance:
  - {node: 13, magnitude: 8.2e-3, phase_deg: 0.0}
  - {node: 17, magnitude: 8.2e-3, phase_deg: 0.0}
faults:
  - name: left_lock
    kind: damper_lock
    support: left
    position: [0.0, -4.8e-4]
    growth: ramp
    onset: 0.4
    duration: 0.5
  - name: right_lock
    kind: damper_lock
    support: right
    position: [0.0, -4.8e-4]
    growth: ramp
    onset: 0.4
    duration: 0.5
events: []
