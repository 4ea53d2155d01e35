# jeffcott_plain: a flexible Jeffcott-type rotor on two plain journal bearings, for oil whirl
# and whip (fault_oil_whip). All SI; node indices are 0-based. Schema: docs/model_files.md.
format: rotor_sim_ros/model/1
name: jeffcott_plain
description: >-
  Uniform steel shaft 0.8 m long, 30 mm diameter, 8 elements, with a central thin disk
  (15 kg, radius 0.115 m: Ip = m r²/2, Id = m r²/4) at node 4, on two plain cylindrical
  journal bearings (D = 40 mm, L = 12 mm, radial clearance 50 µm, one axial supply groove of
  20° at the top, oil of 0.012 Pa·s, laminar, Reynolds cavitation) at the end nodes 0 and 8.
  Running speed 3000 rpm. The first bending critical speed on pinned supports is 34.0 Hz
  (the Jeffcott formula sqrt(48 EI/L³ / (m + 17/35 m_shaft)) gives 34.1 Hz); the shaft is
  soft against the films (about 0.8 against 4–8 MN/m), so the first forward critical on these
  bearings is near it, 31.5 Hz (1890 rpm). Each bearing carries 95 N: at 4233 rpm
  (Sommerfeld number 0.68, eccentricity 0.62) the first forward mode's log decrement crosses
  zero and the rotor whips at that mode's 32 Hz. Not a model of a real machine.
rotor:
  material: {E: 2.11e+11, G: 8.12e+10, rho: 7810.0}  # Pa, Pa, kg/m³
  shear_coefficient: cowper
  nodes_z: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
  elements:
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
    - {od: 0.03, id: 0.0}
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
