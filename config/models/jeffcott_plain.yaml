# jeffcott: a small Jeffcott-type rotor on two tilting-pad bearings, for quick runs and tests.
# All SI; node indices are 0-based. Schema: docs/model_files.md.
format: rotor_sim_ros/model/1
name: jeffcott_plain
description: >-
  Uniform steel shaft 0.8 m long, 40 mm diameter, 8 elements, with a central thin disk
  (15 kg, radius 0.115 m: Ip = m r²/2, Id = m r²/4) at node 4, on two small four-pad
  tilting-pad bearings (load between pads, preload 0.2, laminar) at the end nodes 0 and 8.
  Running speed 3000 rpm (314.16 rad/s). The first bending critical speed of the shaft and
  disk on pinned supports is approximately 362 rad/s (57.7 Hz, 3460 rpm; rotor FE model,
  non-rotating); the Jeffcott formula sqrt(48 EI/L³ / (m + 17/35 m_shaft)) gives 363 rad/s.
  The oil films are much softer than the shaft, so the critical speeds on these bearings
  are lower than that. Pad mass and inertia are derived from an 8 mm thick steel pad.
  Not a model of a real machine.
rotor:
  material: {E: 2.11e+11, G: 8.12e+10, rho: 7810.0}  # Pa, Pa, kg/m³
  shear_coefficient: cowper
  nodes_z: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
  elements:
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
    - {od: 0.04, id: 0.0}
  disks:
    - {name: disk, node: 4, m: 15.0, Id: 0.04959375, Ip: 0.0991875}
  damping: {kind: none}
supports:
  - name: left
    node: 0
    type: plain
    bearing: &bearing
      diameter: 0.04
      length: 0.012                # L/D = 0.3
      clearance: 5.0e-5            # radial, C/R = 2.5e-3
      grooves_deg: [90]            # one axial supply groove at the top, in the unloaded half
      groove_width_deg: 20
      viscosity: 0.012
      density: 860.0
      n_elements: 120
      axial_exponent: 2.0
      turbulence: false
      cavitation: reynolds
  - name: right
    node: 8
    type: plain
    bearing: *bearing
operating:
  speed_rpm: 3000.0
  gravity: 9.80665
unbalance:
  - {node: 4, magnitude: 2.0e-4, phase_deg: 0.0}
outputs:
  record_nodes: [4]                # the disk
integration:
  dt: 1.0e-6                       # RK4: its light pads need it (test_simulation.py)
  contact_threshold: 0.0
  on_contact: continue          # a closed film goes into solid contact (integration.contact) and the run goes on
sensor_noise: 0.0
