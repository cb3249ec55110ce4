# The LionFly of the Appendix B design studies (Mateti 2012, App. B.1.1-B.1.2): the LF1203
# bimorph, wing and pitch hinge (Chapter 4) on the slider-rocker the appendix studies:
# coupler link L_AB = 2 mm, vertical offset r4 = 1 mm, flexures of SUEX t_f = 25 um,
# w_O = 6 mm, w_A = w_B = 3 mm, E_f = 2.8 GPa, initial flap angle phi_0 = 45 deg.
# The appendix does not print the flexure lengths: "designed to flap at a maximum of 90 deg
# at resonance, which sets the flexure lengths". They follow here from that rule
# (flapopt.devices.lionfly.flexure_lengths: each hinge just reaches the yield angle (3.1)
# of SUEX, sigma_y = 86 MPa, over phi_0 +- 45 deg), evaluated at the middle of the crank
# lengths studied, L_OA = 0.5 mm, and then held fixed while the studies vary the geometry
# (tests/test_appendix_b.py checks them against the rule).
name: AppendixB
description: LionFly of the Appendix B design studies (LF1203 bimorph and wing)
model: flap_pitch

environment:
  air_density: 1.28 kg/m^3          # Table 4.3.1
  gravity: 9.81 m/s^2

materials:
  SUEX: {youngs_modulus: 2.80 GPa, density: 1190 kg/m^3}   # Table 4.3.1

flexure_model:
  characteristic_radius_factor: 0.8517   # gamma, Table 4.3.1
  stiffness_coefficient: 2.6762          # K_Theta, Table 4.3.1

# The Table 3.4.1 bimorph of LF1203 (2 mm x 16 mm part, Sec. 4.3). Its free length is not printed:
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
  rated_voltage: 150 V                 # Sec. 3.2.3: +-150 V bimorphs

transmission:                        # Table 4.3.3
  coupler_link_length: 2.00 mm       # L_AB (B.1.2)
  crank_length: 0.50 mm              # L_OA (B.1.2 studies 0-1 mm)
  vertical_offset: 1.00 mm           # r4 (B.1.2)
  mass: 21.62 mg                     # m_mech
  reference: operating               # actuator and flexures unstrained at phi_0 (Sec. 4.2.1)
  initial_flap_angle: 45 deg         # phi_0 (B.1.1-B.1.2)

# B.1.2: t_f = 25 um, w_O = 6 mm, w_A = w_B = 3 mm; lengths from the 90 deg stroke rule.
flexures:
  O: {length: 0.3196 mm, thickness: 25 um, width: 6 mm}
  A: {length: 0.2804 mm, thickness: 25 um, width: 3 mm}
  B: {length: 0.0991 mm, thickness: 25 um, width: 3 mm}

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
  # Table 4.3.4 prints the inertias in "g mm^2"; with m_w = 10.44 mg they are mg mm^2.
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
  # t_psi = 25.74 um and k_psi = 44.05 uN m are tabulated; the hinge length is not. We take
  # L_psi = 1.00 mm (like L_O and L_A) and the width from (B.21) that gives k_psi.
  pitch_hinge: {length: 1.00 mm, thickness: 25.74 um, width: 4.857 mm}
  spar:
    mass: 8.62 mg
    inertia_yy: 170.82 mg*mm^2
    added_inertia_yy: 1.40 mg*mm^2

aerodynamics:                        # Table 4.3.1
  normal_force_model: sine           # C_N = 3.4 sin(alpha), eq. (4.30)
  normal_force_coefficient: 3.4
  rotational_damping_coefficient: 5.0

# Table 4.3.4 (mN um s = 1e-9 N m s). The 'air' column was tuned for the linear model,
# in which the aerodynamic forces are absent: it is `tuned_air`, used only by the linear
# air model (air_model: tuned_damping, Fig. 4.3.4). Every analysis with the quasi-steady
# aerodynamics takes the vacuum damping, in air too (Sec. 4.3.1, (B.6)).
damping:
  flap: {vacuum: 10.02 mN*um*s, tuned_air: 19.60 mN*um*s}
  pitch: {vacuum: 4.46 mN*um*s, tuned_air: 5.70 mN*um*s}
