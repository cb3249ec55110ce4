# The Penn State clapping-wing NAV (Mateti 2012, Chapter 2; Table 2.3.1): one wing set of
# two aerofoils (A, B) on a rigid wing rod that pivots at the fulcrum O and is pushed by a
# PZT-5H T-beam at L_G. Inputs only; flapopt derives k_T, k_phi, k_psi and the inertias
# (see flapopt/clapping_device.py for how the inertias are estimated: the SolidWorks
# values of the dissertation are not listed).
name: PSNAV
description: Clapping-wing NAV driven by a PZT-5H T-beam (Chapter 2)
model: clapping

environment:
  air_density: 1.2 kg/m^3
  gravity: 9.81 m/s^2

actuator:                            # outer T-beam, Sec. 2.2.1 and Table 2.3.1
  material: PZT-5H                   # E = 63 GPa (Table 2.3.1)
  length: 20.2 mm                    # L_act
  pin_length: 1.63 mm                # L_pin
  width: 1 mm                        # s
  height: 1 mm                       # h
  web_thickness: 245 um              # b (Sec. 2.2.1 optimum)
  flange_thickness: 331 um           # t
  # Table 2.3.1's I_T; the elastic section of b, t above gives 0.0365 mm^4 (-1.5 %).
  second_moment: 0.0371 mm^4
  d31: -265 pm/V                     # Table A.1.2
  relative_permittivity: 3400        # Table A.1.2
  d31_increase: 0.4                  # Sec. A.1.4.2: +40 % at the high drive fields used
  d31_saturation_field: 0.25 V/um    # assumed shape of the rise (not in the text)

lever:
  actuator_arm: 1.68 mm              # L_G
  rod_mass: 23 mg                    # m_R
  rod_length: 6 cm                   # Sec. 2.2.3

aerofoil:                            # Table 2.3.1, one aerofoil
  span: 37.5 mm                      # R
  chord: 17 mm                       # c
  frame_mass: 116 mg                 # m_F
  membrane_thickness: 12.5 um        # t_mylar
  membrane_material: Mylar           # E = 4 GPa (Table 2.3.1)
  center_of_mass_span: 17.5 mm       # R_cg,x
  center_of_mass_chord: 8.5 mm       # R_cg,y
  # Table 2.3.1: I_flex = 3.3e-6 mm^4 with the 12.5 um Mylar gives w = 20.3 mm; the
  # 150 um gap of Sec. 2.2.3 (the table's "1.5 um" is a slip) gives k_flex = 0.088 N mm.
  hinge: {length: 150 um, thickness: 12.5 um, width: 20.28 mm, material: Mylar}

aerodynamics:                        # Andersen, Pesavento & Wang (2005), Sec. 2.3
  translational_circulation: 1.2     # C_T
  rotational_circulation: 3.14159    # C_R = pi
  drag_at_zero: 0.4                  # C_D(0) = A - B
  drag_at_normal: 2.4                # C_D(pi/2) = A + B

# (2.8) gives no values. Assumed: 5 % of critical damping of the uncoupled flap and pitch
# modes (joint friction at O and hinge losses), c = 0.1 sqrt(k J), the aerodynamic loads
# coming on top; the resonant amplitudes and thrusts scale with this choice.
damping:
  flap: 1.63 uN*m*s
  pitch: 0.110 uN*m*s
