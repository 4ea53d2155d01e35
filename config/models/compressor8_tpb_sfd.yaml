# compressor8_tpb_sfd: the paper's 8-stage compressor rotor on tilting-pad bearings in squeeze-film dampers.
# All SI; node indices are 0-based (paper node = index + 1). Schema: docs/model_files.md.
format: rotor_sim_ros/model/1
name: compressor8_tpb_sfd
description: >-
  Reconstructed (plausible, NOT the paper's true) geometry of the 8-stage back-to-back
  centrifugal compressor of the paper (Sec. VI, Tables 1, 4, 5), the project's
  reconstruction (docs/model_files.md). Only the total mass (1292.28 kg), length (2.9591 m),
  30 elements / 31 nodes, bearing nodes (paper 5 and 27 = indices 4 and 26), journal
  diameter and speed (837.76 rad/s) come from the paper; shaft diameters and the 8 disks
  are assumed. Both bearings are the Table 1 four-pad tilting-pad bearing, load between
  pads, with n = 2.25 (Sec. V) and Ng-Pan-Elrod turbulence. Pad mass and inertia are not
  in the paper: derived from a 25.4 mm thick steel pad (7850 kg/m³). Gravity is applied
  (the json reference runs had none). Unbalance: the Table 4 API value 2.05e-3 kg·m in
  all, half at each of disks #4 and #5 (nodes 13, 17), in phase. Each bearing sits in the Table 2
  finite-length squeeze-film damper (27.22 kg housing, no centering spring, n = 2 assumed
  after Shelley-Ettles since the paper gives none for the damper): 144 DOF as in the paper.
rotor:
  material: {E: 2.11e+11, G: 8.12e+10, rho: 7810.0}  # Pa, Pa, kg/m³
  shear_coefficient: cowper
  nodes_z: [  # m, 31 nodes (0-based index = paper node - 1)
    0.0, 0.1, 0.2, 0.3, 0.4,
    0.4981409090909, 0.5962818181818, 0.6944227272727, 0.7925636363636, 0.8907045454545,
    0.9888454545455, 1.0869863636364, 1.1851272727273, 1.2832681818182, 1.3814090909091,
    1.47955, 1.5776909090909, 1.6758318181818, 1.7739727272727, 1.8721136363636,
    1.9702545454545, 2.0683954545455, 2.1665363636364, 2.2646772727273, 2.3628181818182,
    2.4609590909091, 2.5591, 2.6591, 2.7591, 2.8591,
    2.9591]
  elements:
    - {od: 0.127, id: 0.0}  # element 0: nodes 0-1
    - {od: 0.1397, id: 0.0} # element 1: nodes 1-2
    - {od: 0.1524, id: 0.0} # element 2: nodes 2-3
    - {od: 0.1524, id: 0.0} # element 3: nodes 3-4
    - {od: 0.1524, id: 0.0} # element 4: nodes 4-5
    - {od: 0.1778, id: 0.0} # element 5: nodes 5-6
    - {od: 0.2032, id: 0.0} # element 6: nodes 6-7
    - {od: 0.2032, id: 0.0} # element 7: nodes 7-8
    - {od: 0.2032, id: 0.0} # element 8: nodes 8-9
    - {od: 0.2032, id: 0.0} # element 9: nodes 9-10
    - {od: 0.2032, id: 0.0} # element 10: nodes 10-11
    - {od: 0.2032, id: 0.0} # element 11: nodes 11-12
    - {od: 0.2032, id: 0.0} # element 12: nodes 12-13
    - {od: 0.2032, id: 0.0} # element 13: nodes 13-14
    - {od: 0.2159, id: 0.0} # element 14: nodes 14-15
    - {od: 0.2159, id: 0.0} # element 15: nodes 15-16
    - {od: 0.2032, id: 0.0} # element 16: nodes 16-17
    - {od: 0.2032, id: 0.0} # element 17: nodes 17-18
    - {od: 0.2032, id: 0.0} # element 18: nodes 18-19
    - {od: 0.2032, id: 0.0} # element 19: nodes 19-20
    - {od: 0.2032, id: 0.0} # element 20: nodes 20-21
    - {od: 0.2032, id: 0.0} # element 21: nodes 21-22
    - {od: 0.2032, id: 0.0} # element 22: nodes 22-23
    - {od: 0.2032, id: 0.0} # element 23: nodes 23-24
    - {od: 0.1778, id: 0.0} # element 24: nodes 24-25
    - {od: 0.1524, id: 0.0} # element 25: nodes 25-26
    - {od: 0.1524, id: 0.0} # element 26: nodes 26-27
    - {od: 0.1524, id: 0.0} # element 27: nodes 27-28
    - {od: 0.1397, id: 0.0} # element 28: nodes 28-29
    - {od: 0.127, id: 0.0}  # element 29: nodes 29-30
  disks:
    - {name: disk1, node: 7, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk2, node: 9, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk3, node: 11, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk4, node: 13, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk5, node: 17, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk6, node: 19, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk7, node: 21, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
    - {name: disk8, node: 23, m: 83.96450434805273, Id: 1.556142147250577, Ip: 3.022722156529898}
  damping: {kind: none}
supports:
  - name: left
    node: 4                        # paper node 5
    type: tilting_pad
    bearing:                       # Table 1
      diameter: 0.1524
      length: 0.1524
      pad_clearance: 1.524e-4
      bearing_clearance: 1.524e-4  # preload 0
      viscosity: 0.0115
      density: 861.0
      n_elements: 30
      axial_exponent: 2.25         # paper Sec. V, L/D = 1
      turbulence: true
      cavitation: reynolds
      pivot_force: printed
      pivot_location: face         # tilt about a point of the pad face (eqs (7), (13))
      pad_weight: true             # the pads' weight force and moment
      housing_acceleration: true   # the pads feel the housing's acceleration
      pads:
        pivot_angles_deg: [45, 135, 225, 315]
        arc_deg: 75                # 5π/12
        offset: 0.5
        mass: 3.5422               # kg: pad_mass_properties of the geometry below
        inertia: 4.2127e-3         # kg·m² about the pivot (face), likewise
        geometry: {thickness: 0.0254, density: 7850.0}
        pivot_stiffness: 8.756e+8
        pivot_damping: 350.0
        rot_stiffness: 226.0
        rot_damping: 0.226
    damper:                        # Table 2
      diameter: 0.254
      length: 0.1524
      clearance: 5.08e-4
      viscosity: 0.04
      housing_mass: 27.22
      n_elements: 120               # within 0.1 % of the converged force up to ε = 0.5 (docs/model.md)
      axial_exponent: 2.0          # Shelley–Ettles n = 2 for short films; not given by the paper
      cavitation: reynolds
      centering_stiffness: 0.0     # "w/o center spring"
      centering_damping: 0.0
  - name: right
    node: 26                       # paper node 27
    type: tilting_pad
    bearing:                       # Table 1
      diameter: 0.1524
      length: 0.1524
      pad_clearance: 1.524e-4
      bearing_clearance: 1.524e-4  # preload 0
      viscosity: 0.0115
      density: 861.0
      n_elements: 30
      axial_exponent: 2.25         # paper Sec. V, L/D = 1
      turbulence: true
      cavitation: reynolds
      pivot_force: printed
      pivot_location: face         # tilt about a point of the pad face (eqs (7), (13))
      pad_weight: true             # the pads' weight force and moment
      housing_acceleration: true   # the pads feel the housing's acceleration
      pads:
        pivot_angles_deg: [45, 135, 225, 315]
        arc_deg: 75                # 5π/12
        offset: 0.5
        mass: 3.5422               # kg: pad_mass_properties of the geometry below
        inertia: 4.2127e-3         # kg·m² about the pivot (face), likewise
        geometry: {thickness: 0.0254, density: 7850.0}
        pivot_stiffness: 8.756e+8
        pivot_damping: 350.0
        rot_stiffness: 226.0
        rot_damping: 0.226
    damper:                        # Table 2
      diameter: 0.254
      length: 0.1524
      clearance: 5.08e-4
      viscosity: 0.04
      housing_mass: 27.22
      n_elements: 120               # within 0.1 % of the converged force up to ε = 0.5 (docs/model.md)
      axial_exponent: 2.0          # Shelley–Ettles n = 2 for short films; not given by the paper
      cavitation: reynolds
      centering_stiffness: 0.0     # "w/o center spring"
      centering_damping: 0.0
operating:
  speed: 837.76                    # rad/s (8000 rpm)
  gravity: 9.80665
unbalance:                         # Table 4 API unbalance at disks #4 and #5
  - {node: 13, magnitude: 1.025e-3, phase_deg: 0.0}
  - {node: 17, magnitude: 1.025e-3, phase_deg: 0.0}
outputs:
  record_nodes: [13, 17]           # disks #4 and #5
integration:
  dt: 8.0e-6                       # Table 4
  contact_threshold: 0.0
  on_contact: continue          # a closed film goes into solid contact (integration.contact) and the run goes on
sensor_noise: 0.0
