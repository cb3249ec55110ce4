# LF1203-redesign: the optimum of flapopt study hover_robust (problem optimize)
# objective lift_per_weight = 0.5075335761260751, lift-to-weight 0.5075335761260751; IPOPT Solve_Succeeded; verified: yes
# study config sha256 5560e2abec18f0fc930ab22ac7779a9fa34f9f4d8c0969b1b6f66e51ada0ea1a
# input hover_robust.yaml sha256 cb3b8eb4ff3044e966577db032fa4877519094ae4b7ea749fe1cf8d528e61408
# input hover.yaml sha256 800c7d65681c754c5dd46cfc5c96977bb04891e85fa335d23a046353113bc212
# input ../devices/lf1203_redesign.yaml sha256 755d011153c934c05aea7a567a9d9781415b9f3010da11569201d787c59b718f
# the optimal drive (a study's, not a device value): frequency 99.23600715825832 Hz, dc -1.5232167434864826e-08 V, ac 163.96098218607597 V
# designed values (written below in SI, to round-trip exactly):
#   wing.planform.span_scale = 0.6
#   wing.planform.chord_scale = 0.6683594595
#   wing.mass_properties.membrane_thickness = 1 um
#   wing.mass_properties.vein_thickness = 20 um
#   wing.leading_edge_spar.width = 168.3704311 um
#   wing.leading_edge_spar.thickness = 250 um
#   wing.pitch_hinge.thickness = 16.94358048 um
#   wing.pitch_hinge.width = 1376.378971 um
#   wing.pitch_hinge.length = 415.3936371 um
#   transmission.crank_length = 0.3 mm
#   transmission.coupler_link_length = 1000.000019 um
#   transmission.vertical_offset = 2 mm
#   flexures.O.thickness = 39.63742364 um
#   flexures.A.thickness = 39.63742364 um (tied to flexures.O.thickness)
#   flexures.B.thickness = 39.63742364 um (tied to flexures.O.thickness)
#   flexures.O.width = 2000.334753 um
#   flexures.O.length = 751.1625082 um
#   flexures.A.width = 890.5451929 um
#   flexures.A.length = 1769.315945 um
#   flexures.B.width = 500.0000229 um
#   flexures.B.length = 1823.662512 um
#   actuator.free_length = 19631.3829 um
#   actuator.width = 1000 um
#   actuator.piezo_thickness = 142.7695437 um
#   actuator.shim_thickness = 50 um
#   transmission.frame_rated_load = 29.230283 mN
# everything else as in lf1203_redesign.yaml with the study's device_overrides
name: LF1203-redesign
description: Model-based redesign of the LionFly (Sec. 4.4) - light wing, 45 deg,
  thin pitch hinge (the optimum of study hover_robust)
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
  piezo_thickness: 0.00014276954368481494 m
  shim_thickness: 4.9999999999999996e-05 m
  width: 0.001 m
  free_length: 0.01963138289600685 m
  mass: null
  d31: -274 pm/V
  d31_field_coefficient: 4.5e-22 m^3/V^3
  rated_voltage: null
  clamped_length: 2.16 mm
  extra_mass_per_area: 0.34375 mg/mm^2
  drive_scheme: biased
transmission:
  coupler_link_length: 0.0010000000191339874 m
  crank_length: 0.0003 m
  vertical_offset: 0.002 m
  mass: null
  reference: operating
  initial_flap_angle: 45 deg
  link_thickness: 250 um
  frame_mass_per_load: 0.1682 mg/mN
  frame_rated_load: 0.029230283000605962 N
flexures:
  O:
    length: 0.0007511625082130475 m
    thickness: 3.9637423635438226e-05 m
    width: 0.002000334753385703 m
  A:
    length: 0.0017693159445406593 m
    thickness: 3.9637423635438226e-05 m
    width: 0.0008905451928983977 m
  B:
    length: 0.0018236625116414822 m
    thickness: 3.9637423635438226e-05 m
    width: 0.0005000000229464847 m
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
    chord_scale: 0.66835945949634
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
    length: 0.0004153936370516654 m
    thickness: 1.6943580480211415e-05 m
    width: 0.00137637897117829 m
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2
  leading_edge_spar:
    width: 0.00016837043106254418 m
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
