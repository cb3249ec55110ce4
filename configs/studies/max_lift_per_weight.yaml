# Maximise lift-to-weight of the Sec. 4.4 redesign under the process of Sec. 5.1.1
# (1 um Parylene C membrane on a SUEX structure; limits in flapopt/optimize/processes.py),
# with the frequency free and the AC voltage up to the actuator's rating (300 V, as the
# redesign states). The orbit is part of the NLP; the dissertation's model is used
# (linearised transmission, Sec. 4.2.2), kept inside its validity by the limits below.
name: max_lift_per_weight
description: Lift-to-weight optimum from the Sec. 4.4 redesign, Sec. 5.1.1 process limits
device: ../devices/lf1203_redesign.yaml
problem: optimize
settings:
  environment: air
  kinematics: linearised
  drive: {dc: 0 V, ac: 300 V}         # 0 VDC as in Sec. 4.4
  frequency: 123 Hz                  # replaced by the best point of the start sweep
  process: parylene_membrane
  objective: lift_per_weight
  design:
    - {path: wing.mass_properties.membrane_thickness, lower: 1 um, upper: 20 um, transform: log}
    - {path: wing.mass_properties.vein_thickness, lower: 20 um, upper: 250 um, transform: log}
    - {path: wing.pitch_hinge.thickness, lower: 7.5 um, upper: 75 um, transform: log}
    # L_OA up to 2.6 mm: beyond about 2.67 mm the slider-rocker cannot assemble (4.1)
    - {path: transmission.crank_length, lower: 0.3 mm, upper: 2.6 mm}
    - {path: drive.frequency, lower: 40 Hz, upper: 400 Hz}
    - {path: drive.ac, lower: 10 V, upper: 300 V}
  limits:
    yield_safety_factor: 1.5           # on each hinge's allowed angle (3.1)
    # (3.2) as printed (a fixed-free column) would have the validated LF1203 buckle at its
    # own 75/75 V test point (compressive tip force 78 mN vs 20 mN for hinge A); the
    # hinges are held by rigid links at both ends, so fixed-fixed ends are used.
    buckling: {safety_factor: 1.5, end_condition: fixed-fixed}
    max_flap_pp: 90 deg                # validity of the quasi-steady model (stroke)
    max_pitch: 60 deg                  # |psi|: quasi-steady C_N(alpha) of (4.30)
    toggle_margin: 5 deg               # stay off the slider-rocker's dead point
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  start: {start: 40 Hz, stop: 400 Hz, points: 73}
  multistart: {starts: 8, seed: 1}
  check_exact_kinematics: true    # the optimum's orbit with the full phi(x) too
  sensitivities: true
