# LF1203-redesign: the optimum of flapopt study hover_pmnpt (problem optimize)
# objective lift_per_weight = 0.3883354665463498, lift-to-weight 0.3883354665463498; IPOPT Solve_Succeeded; verified: yes
# study config sha256 46418ae4b0d607b56e3af7a121e4bc06c10ff1cb1294f4a1cdd1ba429adab22e
# input hover_pmnpt.yaml sha256 1098e696ad76168a378ed5930a9774ce6d51ed11eebbe743646838949de9864b
# input hover.yaml sha256 3171f4180a4a48bc3fb30efbd262f9129cf926ab753bdbabf4616cabbb632b0b
# input ../devices/lf1203_redesign.yaml sha256 755d011153c934c05aea7a567a9d9781415b9f3010da11569201d787c59b718f
# the optimal drive (a study's, not a device value): frequency 95.09205963094203 Hz, dc -5.789731906138278e-10 V, ac 127.00097361457212 V
# designed values (written below in SI, to round-trip exactly):
#   wing.planform.span_scale = 0.6
#   wing.planform.chord_scale = 0.6
#   wing.mass_properties.membrane_thickness = 1 um
#   wing.mass_properties.vein_thickness = 20 um
#   wing.leading_edge_spar.width = 129.9695034 um
#   wing.leading_edge_spar.thickness = 250 um
#   wing.pitch_hinge.thickness = 14.28629722 um
#   wing.pitch_hinge.width = 1170.292481 um
#   wing.pitch_hinge.length = 365.3163883 um
#   transmission.crank_length = 0.3 mm
#   transmission.coupler_link_length = 1000 um
#   transmission.vertical_offset = 2 mm
#   flexures.O.thickness = 39.59692259 um
#   flexures.A.thickness = 39.59692259 um (tied to flexures.O.thickness)
#   flexures.B.thickness = 39.59692259 um (tied to flexures.O.thickness)
#   flexures.O.width = 1916.278149 um
#   flexures.O.length = 761.5061818 um
#   flexures.A.width = 500.000002 um
#   flexures.A.length = 1857.616905 um
#   flexures.B.width = 500 um
#   flexures.B.length = 1287.646184 um
#   actuator.free_length = 20000 um
#   actuator.width = 1000 um
#   actuator.piezo_thickness = 225.7795081 um
#   actuator.shim_thickness = 50 um
#   transmission.frame_rated_load = 20.10705409 mN
# everything else as in lf1203_redesign.yaml with the study's device_overrides
name: LF1203-redesign
description: Model-based redesign of the LionFly (Sec. 4.4) - light wing, 45 deg,
  thin pitch hinge (the optimum of study hover_pmnpt)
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
  piezo_thickness: 0.0002257795081479618 m
  shim_thickness: 4.9999999999999996e-05 m
  width: 0.001 m
  free_length: 0.02 m
  mass: null
  d31: -921 pm/V
  d31_field_coefficient: 0 m^3/V^3
  rated_voltage: null
  clamped_length: 2.16 mm
  extra_mass_per_area: 0.34375 mg/mm^2
  drive_scheme: biased
  piezo_material: PMN-PT
transmission:
  coupler_link_length: 0.001 m
  crank_length: 0.0003 m
  vertical_offset: 0.002 m
  mass: null
  reference: operating
  initial_flap_angle: 45 deg
  link_thickness: 250 um
  frame_mass_per_load: 0.1682 mg/mN
  frame_rated_load: 0.020107054085196533 N
flexures:
  O:
    length: 0.0007615061818487603 m
    thickness: 3.9596922589444265e-05 m
    width: 0.0019162781485714225 m
  A:
    length: 0.0018576169048376708 m
    thickness: 3.9596922589444265e-05 m
    width: 0.000500000001964795 m
  B:
    length: 0.0012876461838938766 m
    thickness: 3.9596922589444265e-05 m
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
    chord_scale: 0.6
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
    length: 0.0003653163883210157 m
    thickness: 1.4286297216421649e-05 m
    width: 0.001170292480797676 m
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2
  leading_edge_spar:
    width: 0.00012996950336917302 m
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
