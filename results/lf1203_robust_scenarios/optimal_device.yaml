# LF1203: the optimum of flapopt study lf1203_robust_scenarios (problem optimize)
# objective lift_per_weight = 0.024435988387992887, lift-to-weight 0.024435988387992887; IPOPT Solve_Succeeded; verified: yes
# study config sha256 7c7cb8f4d8b2cc2b8c32176512ab8f4189db6d0a87c7907b1270e5443cdde3b1
# input lf1203_robust_scenarios.yaml sha256 42da0793ccba664086aaa43207e270d796eaf5b32b313f1c1db4baa55dc67188
# input ../devices/lf1203.yaml sha256 4a82ed2daf026763b06667a8cea02f5849f200197f742d687570b13a43e80225
# the optimal drive (a study's, not a device value): frequency 43.020991563125726 Hz, dc 75.0 V, ac 75.0 V
# designed values (written below in SI, to round-trip exactly):
#   wing.pitch_hinge.length = 2000 um
#   flexures.O.length = 2000 um
#   transmission.crank_length = 0.8058141932 mm
#   wing.pitch_hinge.thickness = 30.37993797 um
# everything else as in lf1203.yaml with the study's device_overrides
name: LF1203
description: SUEX slider-rocker LionFly with a compliant wing pitch hinge (Chapter
  4) (the optimum of study lf1203_robust_scenarios)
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
  piezo_thickness: 135 um
  shim_thickness: 115 um
  width: 2.0 mm
  free_length: 13.84 mm
  mass: 81.69 mg
  d31: -274 pm/V
  d31_field_coefficient: 4.5e-22 m^3/V^3
  rated_voltage: 150 V
transmission:
  coupler_link_length: 3.25 mm
  crank_length: 0.0008058141932015025 m
  vertical_offset: 0.77 mm
  mass: 21.62 mg
  reference: operating
  initial_flap_angle: 2.5 deg
flexures:
  O:
    length: 0.002 m
    thickness: 24.7 um
    width: 5.6 mm
  A:
    length: 1.00 mm
    thickness: 24.7 um
    width: 2.3 mm
  B:
    length: 0.25 mm
    thickness: 24.7 um
    width: 2.3 mm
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
  mass_properties:
    kind: given
    mass: 10.44 mg
    inertia_yy: 1738.17 mg*mm^2
    inertia_xy: -461.07 mg*mm^2
    inertia_xx: 175.17 mg*mm^2
  added_inertia:
    inertia_yy: 117.84 mg*mm^2
    inertia_xy: -37.29 mg*mm^2
    inertia_xx: 14.14 mg*mm^2
  pitch_hinge:
    length: 0.002 m
    thickness: 3.037993797083407e-05 m
    width: 4.857 mm
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2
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
