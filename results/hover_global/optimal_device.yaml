# LF1203-redesign: the optimum of flapopt study hover_global (problem optimize)
# objective lift_per_weight = 0.6876616973559893, lift-to-weight 0.6876616973559893; IPOPT Solve_Succeeded; verified: yes
# study config sha256 60a7640ebbe01bdd585d9de4c6d3bb1abf3078715c2a6c3576a86bd193690947
# input hover_global.yaml sha256 2db39813e817e748dedf62fa91cf666aafbc8346f8d18b40e2fed5d135b3539e
# input hover.yaml sha256 3171f4180a4a48bc3fb30efbd262f9129cf926ab753bdbabf4616cabbb632b0b
# input ../devices/lf1203_redesign.yaml sha256 755d011153c934c05aea7a567a9d9781415b9f3010da11569201d787c59b718f
# the optimal drive (a study's, not a device value): frequency 97.65105555957568 Hz, dc 7.596613419013093e-09 V, ac 165.16643546199583 V
# designed values (written below in SI, to round-trip exactly):
#   wing.planform.span_scale = 0.6
#   wing.planform.chord_scale = 0.6919157312
#   wing.mass_properties.membrane_thickness = 1 um
#   wing.mass_properties.vein_thickness = 20 um
#   wing.leading_edge_spar.width = 161.3388512 um
#   wing.leading_edge_spar.thickness = 250 um
#   wing.pitch_hinge.thickness = 16.69863907 um
#   wing.pitch_hinge.width = 1372.628529 um
#   wing.pitch_hinge.length = 427.0026315 um
#   transmission.crank_length = 0.3 mm
#   transmission.coupler_link_length = 1000 um
#   transmission.vertical_offset = 2 mm
#   flexures.O.thickness = 40.37350971 um
#   flexures.A.thickness = 40.37350971 um (tied to flexures.O.thickness)
#   flexures.B.thickness = 40.37350971 um (tied to flexures.O.thickness)
#   flexures.O.width = 1830.74632 um
#   flexures.O.length = 777.6107891 um
#   flexures.A.width = 782.1598014 um
#   flexures.A.length = 1774.637387 um
#   flexures.B.width = 500 um
#   flexures.B.length = 1939.674654 um
#   actuator.free_length = 19712.43277 um
#   actuator.width = 1000 um
#   actuator.piezo_thickness = 137.6386958 um
#   actuator.shim_thickness = 50 um
#   transmission.frame_rated_load = 28.079983 mN
# everything else as in lf1203_redesign.yaml with the study's device_overrides
name: LF1203-redesign
description: Model-based redesign of the LionFly (Sec. 4.4) - light wing, 45 deg,
  thin pitch hinge (the optimum of study hover_global)
model: flap_pitch
environment:
  air_density: 1.28 kg/m^3
  gravity: 9.81 m/s^2
materials:
  SUEX:
    youngs_modulus: 2.80 GPa
    density: 1190 kg/m^3
flexure_model:
  characteristic_radius_factor: 0.8517
  stiffness_coefficient: 2.6762
actuator:
  piezo_thickness: 0.00013763869576645764 m
  shim_thickness: 4.9999999999999996e-05 m
  width: 0.001 m
  free_length: 0.01971243277308082 m
  mass: null
  d31: -274 pm/V
  d31_field_coefficient: 4.5e-22 m^3/V^3
  rated_voltage: null
  clamped_length: 2.16 mm
  extra_mass_per_area: 0.34375 mg/mm^2
  drive_scheme: biased
transmission:
  coupler_link_length: 0.001 m
  crank_length: 0.0003 m
  vertical_offset: 0.002 m
  mass: null
  reference: operating
  initial_flap_angle: 45 deg
  link_thickness: 250 um
  frame_mass_per_load: 0.1682 mg/mN
  frame_rated_load: 0.028079983001253053 N
flexures:
  O:
    length: 0.0007776107891497429 m
    thickness: 4.037350970501073e-05 m
    width: 0.0018307463203327897 m
  A:
    length: 0.0017746373874107726 m
    thickness: 4.037350970501073e-05 m
    width: 0.0007821598014260249 m
  B:
    length: 0.001939674653692049 m
    thickness: 4.037350970501073e-05 m
    width: 0.0005 m
wing:
  root_offset_x: 3.00 mm
  root_offset_y: -0.21 mm
  planform:
    kind: table
    radius:
    - 0.000 mm
    - 1.005 mm
    - 2.010 mm
    - 3.015 mm
    - 4.020 mm
    - 5.025 mm
    - 6.030 mm
    - 7.035 mm
    - 8.040 mm
    - 9.045 mm
    - 10.050 mm
    - 11.055 mm
    - 12.060 mm
    - 13.065 mm
    - 14.070 mm
    - 15.075 mm
    - 16.080 mm
    - 17.085 mm
    - 18.090 mm
    - 19.095 mm
    - 20.100 mm
    chord:
    - 4.753 mm
    - 5.272 mm
    - 5.725 mm
    - 6.111 mm
    - 6.429 mm
    - 6.681 mm
    - 6.866 mm
    - 6.984 mm
    - 7.034 mm
    - 7.018 mm
    - 6.936 mm
    - 6.786 mm
    - 6.569 mm
    - 6.285 mm
    - 5.934 mm
    - 5.517 mm
    - 5.032 mm
    - 4.481 mm
    - 3.863 mm
    - 3.177 mm
    - 2.425 mm
    leading_edge:
    - 0.000 mm
    - -0.105 mm
    - -0.210 mm
    - -0.314 mm
    - -0.419 mm
    - -0.524 mm
    - -0.629 mm
    - -0.733 mm
    - -0.838 mm
    - -0.943 mm
    - -1.048 mm
    - -1.152 mm
    - -1.257 mm
    - -1.362 mm
    - -1.467 mm
    - -1.571 mm
    - -1.676 mm
    - -1.781 mm
    - -1.886 mm
    - -1.990 mm
    - -2.095 mm
    span_scale: 0.6
    chord_scale: 0.691915731245726
  mass_properties:
    kind: layers
    membrane_thickness: 1e-06 m
    membrane_material: Parylene-C
    vein_thickness: 1.9999999999999998e-05 m
    vein_material: SUEX
    vein_area_fraction: 0.2982
  added_inertia:
    inertia_yy: 117.84 mg*mm^2
    inertia_xy: -37.29 mg*mm^2
    inertia_xx: 14.14 mg*mm^2
  pitch_hinge:
    length: 0.00042700263147292197 m
    thickness: 1.669863907395012e-05 m
    width: 0.0013726285288627655 m
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2
  leading_edge_spar:
    width: 0.00016133885121275384 m
    thickness: 0.00025 m
    material: SUEX
aerodynamics:
  normal_force_model: sine
  normal_force_coefficient: 3.4
  rotational_damping_coefficient: 5.0
damping:
  flap:
    vacuum: 10.02 mN*um*s
    tuned_air: 19.60 mN*um*s
  pitch:
    vacuum: 4.46 mN*um*s
    tuned_air: 5.70 mN*um*s
