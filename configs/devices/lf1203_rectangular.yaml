# LF1203 with the simplified rectangular wing of Sec. 5.1.2 (Fig. 5.1.2): the LF1203
# actuator, mechanism, spar and pitch hinge (Chapter 4), and a rectangular SUEX wing of
# span R, aspect ratio AR = R / c_bar and one average thickness t_avg, whose mass and
# inertias (5.1) and added inertias follow from the rectangle (about the LF1203 root
# offsets) and whose aerodynamic integrals (5.3)-(5.4) too. R and AR start at LF1203's
# (20.1 mm, 20.1 / 5.81); t_avg = 40 um is the stated value in the 20-75 um range of
# Sec. 5.1.1 (LF1203's own wing, 10.44 mg over 116.9 mm^2, is equivalent to 75 um).
name: LF1203-rectangular
description: LF1203 actuator and mechanism with the simplified rectangular wing of Sec. 5.1.2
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
  rated_voltage: 150 V                 # Sec. 3.2.3: +-150 V bimorphs

transmission:                        # Table 4.3.3
  coupler_link_length: 3.25 mm       # L_AB
  crank_length: 0.75 mm              # L_OA
  vertical_offset: 0.77 mm           # r4
  mass: 21.62 mg                     # m_mech
  reference: operating               # actuator and flexures unstrained at phi_0 (Sec. 4.2.1)
  initial_flap_angle: 2.5 deg        # phi_0

# Table 4.3.3 gives the mean thickness and the stiffnesses; the widths (as in LF07,
# Table 3.4.2) reproduce k_A = 18.43, k_B = 73.73, k_O = 44.88 uN m through (4.7).
flexures:
  O: {length: 1.00 mm, thickness: 24.7 um, width: 5.6 mm}
  A: {length: 1.00 mm, thickness: 24.7 um, width: 2.3 mm}
  B: {length: 0.25 mm, thickness: 24.7 um, width: 2.3 mm}

wing:                                # Table 4.3.4
  root_offset_x: 3.00 mm             # x_r
  root_offset_y: -0.21 mm            # y_r
  planform: {kind: rectangle, span: 20.1 mm, aspect_ratio: 3.457}
  mass_properties: {kind: uniform, thickness: 40 um, material: SUEX}
  added_inertia: computed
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
