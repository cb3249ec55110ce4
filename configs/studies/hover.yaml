# A LionFly that hovers? The whole device optimised for lift-to-weight: the Sec. 4.4
# redesign under the Sec. 5.1.1 process (1 um Parylene C membrane on SUEX), with the wing's
# size, the pitch hinge, the transmission and the actuator free, not only the thicknesses
# of max_lift_per_weight.yaml. The actuator's mass follows from its layers (LF1203 part:
# 70.69 mg of PZT-5H and shim over its 16 mm + 11.00 mg of electrodes, bond and clamp
# material the layers do not account for), and its rating from a rated field: 300 V over
# the 135 um piezo layers of the redesign (the rating scales with the layer thickness).
# The exact slider-rocker kinematics (4.1)-(4.5) inside the NLP: with the linearised
# transmission of Sec. 4.2.2 the optimum (lift/weight 2.67, crank 1.7 mm, 90 deg stroke)
# falls to 0.69 when its orbit is solved with the exact kinematics, so the linearisation
# is not valid over the design space this study opens. Bounds not set by the process
# (Sec. 5.1.1, flapopt/optimize/processes.py) are design-space choices: the wing scaled
# 0.6-1.5x of the LF1203 planform in span and chord, the pitch hinge up to 6 mm wide, an
# actuator 8-20 mm free, 1-4 mm wide, 75-250 um piezo layers (shim as LF1203's).
name: hover
description: Whole-device lift-to-weight optimum of the LionFly redesign (Sec. 4.4, Sec. 5.1.1)
device: ../devices/lf1203_redesign.yaml
device_overrides:
  actuator.mass: null
  actuator.clamped_length: 2.16 mm
  actuator.extra_mass: 11.00 mg
problem: optimize
settings:
  environment: air
  kinematics: exact
  drive: {dc: 0 V, ac: 300 V}
  frequency: 123 Hz
  process: parylene_membrane
  objective: lift_per_weight
  design:
    # wing: size (the LF1203 planform scaled) and layers
    - {path: wing.planform.span_scale, lower: 0.6, upper: 1.5}
    - {path: wing.planform.chord_scale, lower: 0.6, upper: 1.5}
    - {path: wing.mass_properties.membrane_thickness, lower: 1 um, upper: 20 um, transform: log}
    - {path: wing.mass_properties.vein_thickness, lower: 20 um, upper: 250 um, transform: log}
    # pitch hinge
    - {path: wing.pitch_hinge.thickness, lower: 7.5 um, upper: 75 um, transform: log}
    - {path: wing.pitch_hinge.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    # transmission
    - {path: transmission.crank_length, lower: 0.3 mm, upper: 2.6 mm}
    # actuator (3.5)-(3.7): stiffness, force gain and mass from its geometry
    - {path: actuator.free_length, lower: 8 mm, upper: 20 mm}
    - {path: actuator.width, lower: 1 mm, upper: 4 mm}
    - {path: actuator.piezo_thickness, lower: 75 um, upper: 250 um}
    # drive
    - {path: drive.frequency, lower: 40 Hz, upper: 400 Hz}
    - {path: drive.ac, lower: 10 V, upper: 450 V}
  limits:
    yield_safety_factor: 1.5
    buckling: {safety_factor: 1.5, end_condition: fixed-fixed}
    max_flap_pp: 90 deg
    max_pitch: 60 deg
    toggle_margin: 5 deg
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  start: {start: 40 Hz, stop: 400 Hz, points: 73}
  multistart: {starts: 48, seed: 1, sampling: latin_hypercube}
  sensitivities: true
  pareto: {points: 5, lowest: 0.2}
