# jeffcott_sfd: the jeffcott rotor with its tilting-pad bearings in squeeze-film dampers on
# centering springs, badly designed: the damper's jump. All SI; node indices are 0-based.
# Schema: docs/model_files.md.
format: rotor_sim_ros/model/1
name: jeffcott_sfd
description: >-
  The rotor of the jeffcott model (uniform steel shaft 0.8 m, 40 mm, 8 elements, 15 kg
  central thin disk at node 4, 22.85 kg in all) on its two four-pad tilting-pad bearings
  (projected pivot force), each in a squeeze-film damper: D = 80 mm, L = 15 mm,
  Cd = 300 um, 0.02 Pa.s, a 2 kg housing on a 1e6 N/m centering spring. The spring carries
  half the rotor, the housing and the pads, 133.3 N: a static eccentricity of 133 um
  (0.44 Cd). Its stiffness in series with the shaft's puts the first forward critical on
  the springs at 35 Hz (2105 rpm); the damper, lightly damped about that eccentricity,
  stiffens as the orbit fills it, so at the large unbalance of 1.5e-3 kg.m (66 um of the
  22.85 kg) the response curve bends over: between about 2460 and 2640 rpm the rotor runs
  on a large or a small orbit and jumps between them on a run-up and a coast-down
  (docs/faults.md). Not a model of a real machine.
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
    type: tilting_pad
    bearing: &bearing
      diameter: 0.04
      length: 0.02
      pad_clearance: 5.0e-5
      bearing_clearance: 4.0e-5    # preload 0.2
      viscosity: 0.02
      density: 860.0
      n_elements: 16
      axial_exponent: 2.0          # L/D = 0.5 (Shelley–Ettles n = 2)
      turbulence: false
      cavitation: reynolds
      pivot_force: projected       # the pads pass their film force to the housing exactly
      pivot_location: face         # tilt about a point of the pad face (eqs (7), (13))
      pad_weight: true             # the pads' weight force and moment
      housing_acceleration: true   # the pads feel the housing's acceleration
      pads:
        pivot_angles_deg: [45, 135, 225, 315]
        arc_deg: 80
        offset: 0.5
        mass: 0.042177             # kg: pad_mass_properties of the geometry below
        inertia: 4.2386e-6         # kg·m² about the pivot (face), likewise
        geometry: {thickness: 0.008, density: 7850.0}
        pivot_stiffness: 2.0e+8
        pivot_damping: 100.0
        rot_stiffness: 50.0
        rot_damping: 0.05
    damper: &damper
      diameter: 0.08
      length: 0.015
      clearance: 3.0e-4
      viscosity: 0.02
      housing_mass: 2.0
      n_elements: 120
      axial_exponent: 2.0          # Shelley–Ettles n = 2 for short films (L/D = 0.19)
      cavitation: reynolds
      centering_stiffness: 1.0e+6  # carries the weight: static eccentricity 0.44 Cd
      centering_damping: 0.0
  - name: right
    node: 8
    type: tilting_pad
    bearing: *bearing
    damper: *damper
operating:
  speed_rpm: 2500.0                # inside the bistable band
  gravity: 9.80665
unbalance:
  - {node: 4, magnitude: 1.5e-3, phase_deg: 0.0}
outputs:
  record_nodes: [4]                # the disk
integration:
  dt: 1.0e-6                       # RK4: its light pads need it (the jeffcott model's step)
  contact_threshold: 0.0
  on_contact: continue          # a closed film goes into solid contact (integration.contact) and the run goes on
sensor_noise: 0.0
