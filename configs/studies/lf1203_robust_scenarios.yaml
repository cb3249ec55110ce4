# lf1203_robust.yaml by scenarios: 8 LF1203 devices of a scrambled Sobol' draw of the
# same tolerances share one design in one NLP, each with its own orbit at 75 VDC / 75 VAC
# and its own drive frequency (recourse: a built device is driven at its own tuned
# frequency, 30-45 Hz), every limit held in each, the spec's 10 uN lift floor included;
# the objective is their mean lift-to-weight. The design set: the lengths of the pitch
# hinge and of flexure O (set by the masks to well under a tolerance that matters), the
# crank length L_OA (0.3-2.6 mm: beyond about 2.67 mm the slider-rocker cannot assemble,
# (4.1)), the pitch-hinge thickness (designed and toleranced: each scenario's hinge is
# the designed thickness + its 1 um-sigma error, an additive offset about the designed
# value, as the Monte-Carlo builds it) and the frequency (the recourse). At the fixed
# 37 Hz drive no design of the untoleranced set held 10 uN in every one of 4, 8 or 16
# devices (IPOPT found the NLP locally infeasible: the bonding angle's 2 deg moves a
# device's resonance further than these lengths can follow), and the study ran with a
# 7 uN floor; with each device's own frequency the spec's floor holds. Verified as
# lf1203_robust.yaml (1000 Monte-Carlo devices of their own seed, the nominal optimum of
# the same design set beside it), each device's frequency tuned by its own drive NLP
# within 30-45 Hz (verify.tune, as the recourse asks).
name: lf1203_robust_scenarios
description: LF1203 at 75/75 V, 8 toleranced devices sharing one design, each at its own frequency (scenario NLP with recourse)
device: ../devices/lf1203.yaml
problem: optimize
settings:
  environment: air
  kinematics: linearised
  drive: {dc: 75 V, ac: 75 V}
  frequency: 37 Hz
  process: suex
  objective: lift_per_weight
  design:
    - {path: wing.pitch_hinge.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    - {path: flexures.O.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    - {path: transmission.crank_length, lower: 0.3 mm, upper: 2.6 mm}
    - {path: wing.pitch_hinge.thickness, lower: 20 um, upper: 75 um, transform: log}
    - {path: drive.frequency, lower: 30 Hz, upper: 45 Hz}
  limits:
    yield_safety_factor: 1.5
    buckling: null
    max_pitch: 60 deg
    min_mean_lift: 10 uN
  mesh: {intervals: 40, degree: 4}
  robust:
    method: scenarios
    scenarios: {sampling: sobol, devices: 8, seed: 3}
    recourse: [drive.frequency]
    tolerances:
      - {path: flexures.O.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: flexures.A.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: flexures.B.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: wing.pitch_hinge.thickness, sigma: 1 um, why: thinned pitch-hinge film}
      - {path: flexures.O.width, sigma: 10 um, why: photolithography}
      - {path: wing.pitch_hinge.width, sigma: 10 um, why: photolithography}
      - {path: transmission.initial_flap_angle, sigma: 2 deg, why: wing bonded by hand}
      - {path: actuator.free_length, sigma: 0.1 mm, why: bimorph clamping position}
    verify:
      devices: 1000
      seed: 7
      tune: [{path: drive.frequency, lower: 30 Hz, upper: 45 Hz}]
