# lf1203_robust.yaml by scenarios: 8 LF1203 devices of a scrambled Sobol' draw of the
# same tolerances share one design in one NLP, each with its own orbit at the fixed
# 75 VDC / 75 VAC, 37 Hz drive and every limit held in each; the objective is their mean
# lift-to-weight. The lift floor is 7 uN here, not the spec's 10 uN: no design of this set
# holds 10 uN in every one of 4, 8 or 16 such devices (IPOPT converges to a point of
# local infeasibility: the bonding angle's 2 deg moves a device's resonance further than
# these lengths can follow at a fixed drive). With 16 devices the NLP did not finish in
# 18 min on this shared machine (8 take seconds). The scenario NLP builds every
# scenario to the design's value of a designed parameter, so the design set here is of
# parameters without a tolerance: the lengths of the pitch hinge and of flexure O (set by
# the masks to well under a tolerance that matters) and the crank length L_OA (0.3-2.6
# mm: beyond about 2.67 mm the slider-rocker cannot assemble, (4.1)). Verified as
# lf1203_robust.yaml: 1000 Monte-Carlo devices of their own seed, the nominal optimum of
# the same design set beside it.
name: lf1203_robust_scenarios
description: LF1203 at its fixed 37 Hz drive, 8 toleranced devices sharing one design (scenario NLP)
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
  limits:
    yield_safety_factor: 1.5
    buckling: null
    max_pitch: 60 deg
    min_mean_lift: 7 uN
  mesh: {intervals: 40, degree: 4}
  robust:
    method: scenarios
    scenarios: {sampling: sobol, devices: 8, seed: 3}
    tolerances:
      - {path: flexures.O.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: flexures.A.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: flexures.B.thickness, sigma: 0.5 um, why: SUEX film thickness}
      - {path: wing.pitch_hinge.thickness, sigma: 1 um, why: thinned pitch-hinge film}
      - {path: flexures.O.width, sigma: 10 um, why: photolithography}
      - {path: wing.pitch_hinge.width, sigma: 10 um, why: photolithography}
      - {path: transmission.initial_flap_angle, sigma: 2 deg, why: wing bonded by hand}
      - {path: actuator.free_length, sigma: 0.1 mm, why: bimorph clamping position}
    verify: {devices: 1000, seed: 7}
