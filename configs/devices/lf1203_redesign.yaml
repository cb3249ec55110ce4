# The model-based redesign of the LionFly (Mateti 2012, Sec. 4.4), built on LF1203.
# Sec. 4.4 changes three things: a 1.35 mg wing (30 um veins, 1 um membrane), an initial
# flap angle of 45 deg, and a pitch hinge t_psi = 7.5 um, L_psi = 352 um; drive 0 VDC with
# 150 and 300 VAC. Everything else is LF1203 (lf1203.yaml). The text leaves open:
#  - the membrane material: Parylene C, the 1 um membrane of the process of Sec. 5.1.1;
#  - how the wing's mass spreads: uniform areal density over the LF1203 planform, veins
#    covering a fraction of it chosen so the wing weighs the stated 1.35 mg (0.2982); its
#    inertias then follow from the planform (not scaled from the CAD values of Table 4.3.4);
#  - the pitch-hinge width: LF1203's 4.857 mm (so k_psi = 3.10 uN m);
#  - the spar, added inertias, damping and aerodynamic coefficients: LF1203's;
#  - k_phi and the amplification: recomputed at 45 deg by the kinematics (the
#    `linearisation_angle` default), which puts the flap mode far above the quoted 117 Hz.
# configs/studies/redesign.yaml reports how the lift peak moves with each of these.
name: LF1203-redesign
description: Model-based redesign of the LionFly (Sec. 4.4) - light wing, 45 deg, thin pitch hinge
model: flap_pitch

environment:
  air_density: 1.28 kg/m^3          # Table 4.3.1
  gravity: 9.81 m/s^2

materials:
  SUEX: {youngs_modulus: 2.80 GPa, density: 1190 kg/m^3}   # Table 4.3.1

flexure_model:
  characteristic_radius_factor: 0.8517   # gamma, Table 4.3.1
  stiffness_coefficient: 2.6762          # K_Theta, Table 4.3.1

# The Table 3.4.1 bimorph (2 mm x 16 mm part, Sec. 4.3). Its free length is not printed:
# 13.84 mm reproduces both k_act = 658.83 N/m and G_act = 328.29 uN/V of Table 4.3.2.
actuator:
  piezo_thickness: 135 um
  shim_thickness: 115 um
  width: 2.0 mm
  free_length: 13.84 mm
  mass: 81.69 mg                     # Table 4.3.2 (measured)
  d31: -274 pm/V
  # Table 3.4.1 prints alpha = 450 "(um/mV)^2", which is not a unit of d31 per field^2;
  # read here as 450 pm/V per (V/um)^2.
  d31_field_coefficient: 4.5e-22 m^3/V^3
  # Sec. 4.4 drives 300 VAC at 0 VDC, "within the operating range of the LF1203 bimorph"
  # (Sec. 3.2.3 speaks of +-150 V bimorphs; the redesign's own statement is taken here).
  rated_voltage: 300 V

transmission:                        # Table 4.3.3
  coupler_link_length: 3.25 mm       # L_AB
  crank_length: 0.75 mm              # L_OA
  vertical_offset: 0.77 mm           # r4
  mass: 21.62 mg                     # m_mech
  reference: operating               # actuator and flexures unstrained at phi_0 (Sec. 4.2.1)
  initial_flap_angle: 45 deg         # phi_0, Sec. 4.4

# Table 4.3.3 gives the mean thickness and the stiffnesses; the widths (as in LF07,
# Table 3.4.2) reproduce k_A = 18.43, k_B = 73.73, k_O = 44.88 uN m through (4.7).
flexures:
  O: {length: 1.00 mm, thickness: 24.7 um, width: 5.6 mm}
  A: {length: 1.00 mm, thickness: 24.7 um, width: 2.3 mm}
  B: {length: 0.25 mm, thickness: 24.7 um, width: 2.3 mm}

wing:                                # Table 4.3.4
  root_offset_x: 3.00 mm             # x_r
  root_offset_y: -0.21 mm            # y_r
  # Table 4.3.4 gives no chord distribution. This planform (span R = 20.1 mm, mean chord
  # 5.81 mm, a rounded chord with a leading edge swept 0.36 c_bar behind the pitch axis at
  # the tip) is fitted to r_cp,x = 13.43 mm and to the three tabulated added inertias
  # (all within 1 %), so that (4.24)-(4.27) and (4.37)-(4.40) agree with the table.
  planform:
    kind: table
    radius: [0.000 mm, 1.005 mm, 2.010 mm, 3.015 mm, 4.020 mm, 5.025 mm, 6.030 mm,
             7.035 mm, 8.040 mm, 9.045 mm, 10.050 mm, 11.055 mm, 12.060 mm, 13.065 mm,
             14.070 mm, 15.075 mm, 16.080 mm, 17.085 mm, 18.090 mm, 19.095 mm, 20.100 mm]
    chord: [4.753 mm, 5.272 mm, 5.725 mm, 6.111 mm, 6.429 mm, 6.681 mm, 6.866 mm, 6.984 mm,
            7.034 mm, 7.018 mm, 6.936 mm, 6.786 mm, 6.569 mm, 6.285 mm, 5.934 mm, 5.517 mm,
            5.032 mm, 4.481 mm, 3.863 mm, 3.177 mm, 2.425 mm]
    leading_edge: [0.000 mm, -0.105 mm, -0.210 mm, -0.314 mm, -0.419 mm, -0.524 mm,
                   -0.629 mm, -0.733 mm, -0.838 mm, -0.943 mm, -1.048 mm, -1.152 mm,
                   -1.257 mm, -1.362 mm, -1.467 mm, -1.571 mm, -1.676 mm, -1.781 mm,
                   -1.886 mm, -1.990 mm, -2.095 mm]
  mass_properties:
    kind: layers
    membrane_thickness: 1 um
    membrane_material: Parylene-C
    vein_thickness: 30 um
    vein_material: SUEX
    vein_area_fraction: 0.2982       # gives the stated wing mass of 1.35 mg
  # LF1203's tabulated added inertias: the planform is unchanged.
  added_inertia:
    inertia_yy: 117.84 mg*mm^2
    inertia_xy: -37.29 mg*mm^2
    inertia_xx: 14.14 mg*mm^2
  # Sec. 4.4: t_psi = 7.5 um, L_psi = 352 um; width as LF1203's hinge (not stated).
  pitch_hinge: {length: 352 um, thickness: 7.5 um, width: 4.857 mm}
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2

aerodynamics:                        # Table 4.3.1
  normal_force_model: sine           # C_N = 3.4 sin(alpha), eq. (4.30)
  normal_force_coefficient: 3.4
  rotational_damping_coefficient: 5.0

# LF1203's Table 4.3.4 (mN um s = 1e-9 N m s): `tuned_air` only for the linear air model
# without aerodynamic forces; with the quasi-steady aerodynamics, the vacuum damping.
damping:
  flap: {vacuum: 10.02 mN*um*s, tuned_air: 19.60 mN*um*s}
  pitch: {vacuum: 4.46 mN*um*s, tuned_air: 5.70 mN*um*s}
