# LionFly LF07 (Mateti 2012, Chapter 3; Tables 3.4.1-3.4.2): single wing, no pitch hinge,
# compliant coupler link.
name: LF07
description: SUEX slider-rocker LionFly prototype 07, flap only (Chapter 3)
model: slider_rocker

environment:
  air_density: 1.28 kg/m^3
  gravity: 9.81 m/s^2

materials:
  SUEX: {youngs_modulus: 2.80 GPa, density: 1190 kg/m^3}
  PZT-5H: {youngs_modulus: 63.0 GPa, density: 7500 kg/m^3}
  shim: {youngs_modulus: 2.0 GPa, density: 1600 kg/m^3}

flexure_model:
  characteristic_radius_factor: 0.8517
  stiffness_coefficient: 2.6762

actuator:                            # Table 3.4.1
  piezo_thickness: 135 um
  shim_thickness: 115 um
  width: 2.0 mm
  free_length: 9.5 mm
  mass: 54.0 mg
  d31: -274 pm/V
  # printed as 450 "(um/mV)^2"; read as 450 pm/V per (V/um)^2 (see lf1203.yaml)
  d31_field_coefficient: 4.5e-22 m^3/V^3
  rated_voltage: 150 V

transmission:                        # Table 3.4.2
  coupler_link_length: 3.25 mm       # L_AB
  crank_length: 520 um               # L_OA
  vertical_offset: 0.10 mm           # r4
  coupler_stiffness: 17.50 N/mm      # k_L
  # Flexures and coupler relaxed in the flat, as-fabricated state (x = 0); the actuator is
  # undeformed at x_ref = 98 um (Table 3.4.2).
  reference: flat
  actuator_reference_position: 98 um

flexures:                            # Table 3.4.2
  O: {length: 670 um, thickness: 33.02 um, width: 5.6 mm}
  A: {length: 670 um, thickness: 32.43 um, width: 2.3 mm}
  B: {length: 275 um, thickness: 34.41 um, width: 2.3 mm}

wing:                                # Table 3.4.2; inertias from CAD, g mm^2 as printed
  mass_properties:
    kind: given
    mass: 18.70 mg
    inertia_yy: 1.80 g*mm^2          # J_w, in vacuum
  added_inertia:
    inertia_yy: 0.12 g*mm^2          # J_am

# c_O = c_O,f + c_O,air (3.4), 8.80 + 7.00 mN um s: the linear model in air has no
# aerodynamic forces, so its air damping is `tuned_air` (air_model: tuned_damping).
damping:
  flap: {vacuum: 8.80 mN*um*s, tuned_air: 15.80 mN*um*s}
