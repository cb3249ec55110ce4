# The same optimisation as max_lift_per_weight.yaml under today's SUEX process (thin
# regions 20-75 um, Sec. 5.1.1; veins up to the 250 um film), starting from LF1203 at its
# test drive (75 VDC) with the AC amplitude up to the actuator's rating (|V_DC| + V_AC <=
# 150 V). LF1203's wing is described here by its layers (a 20 um membrane and 250 um
# veins, Sec. 4.4) so that the thicknesses can vary; the vein area fraction 0.2394 gives
# its 10.44 mg, and the inertias follow from the planform (J_yy 1880 vs 1738 mg mm^2 of
# Table 4.3.4: the uniform-density wing puts more mass outboard than the CAD one).
name: max_lift_per_weight_suex
description: Lift-to-weight optimum from LF1203 under the SUEX process limits (20-75 um)
device: ../devices/lf1203.yaml
device_overrides:
  wing.mass_properties:
    kind: layers
    membrane_thickness: 20 um
    vein_thickness: 250 um
    vein_area_fraction: 0.2394
problem: optimize
settings:
  environment: air
  kinematics: linearised
  drive: {dc: 75 V, ac: 75 V}
  frequency: 37 Hz
  process: suex
  objective: lift_per_weight
  design:
    - {path: wing.mass_properties.membrane_thickness, lower: 20 um, upper: 75 um, transform: log}
    - {path: wing.mass_properties.vein_thickness, lower: 20 um, upper: 250 um, transform: log}
    - {path: wing.pitch_hinge.thickness, lower: 20 um, upper: 75 um, transform: log}
    # L_OA up to 2.6 mm: beyond about 2.67 mm the slider-rocker cannot assemble (4.1)
    - {path: transmission.crank_length, lower: 0.3 mm, upper: 2.6 mm}
    - {path: drive.frequency, lower: 20 Hz, upper: 300 Hz}
    - {path: drive.ac, lower: 10 V, upper: 75 V}
  limits:
    yield_safety_factor: 1.5
    buckling: {safety_factor: 1.5, end_condition: fixed-fixed}
    max_flap_pp: 90 deg
    max_pitch: 60 deg
    toggle_margin: 5 deg
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  start: {start: 20 Hz, stop: 120 Hz, points: 51}
  multistart: {starts: 8, seed: 1}
