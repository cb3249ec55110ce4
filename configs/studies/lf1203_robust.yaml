# Robust redesign of LF1203 at its fixed 75 VDC / 75 VAC, 37 Hz drive (Figs 4.3.6-4.3.8)
# under the fabrication tolerances of lf1203_tolerances.yaml (the same sigmas: films
# 0.5 um, the thinned pitch hinge 1 um, widths 10 um, phi_0 2 deg, the actuator's free
# length 0.1 mm; independent, as there). At that drive lf1203_tolerances.yaml finds 26.6 %
# of the devices within its spec (flap resonance in 35.5-37.5 Hz and at least 10 uN of
# mean lift). How far can a design choice raise it? The design set is small, what a
# fabricator can change without a new actuator: the pitch-hinge thickness (the thinned
# film), the widths of flexure O and of the pitch hinge (the masks) and the thickness of
# the flexure film (one dose: O, A and B one thickness, SUEX 20-75 um). The tolerances
# of designed parameters apply about the designed values.
# The spec's lift floor is a limit here (min_mean_lift 10 uN), with the hinges within
# yield (safety factor 1.5) and the pitch within 60 deg; the resonance window is not a
# limit the optimize kind has (at a fixed drive it stands in for the lift: a device off
# resonance lifts less), so the yield counted is that of the design limits, the lift floor
# among them. Buckling of the coupler hinges is left out, as in
# lf1203_tracked_tolerances.yaml (with its default fixed-free ends it binds below LF1203's
# resonance, which the device was run at).
# Every limit is held with 90 % confidence (k = 1.2816 sigma, first order); the design is
# verified by 1000 Monte-Carlo devices of a seed of their own, beside the nominal
# optimum under the same draws.
name: lf1203_robust
description: LF1203 at its fixed 37 Hz drive, redesigned for the devices that get built (back-off)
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
    - {path: wing.pitch_hinge.thickness, lower: 20 um, upper: 75 um, transform: log}
    - {path: flexures.O.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: wing.pitch_hinge.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: flexures.O.thickness, lower: 20 um, upper: 75 um, transform: log,
       tied: [flexures.A.thickness, flexures.B.thickness]}
  limits:
    yield_safety_factor: 1.5
    buckling: null
    max_pitch: 60 deg
    min_mean_lift: 10 uN
  mesh: {intervals: 40, degree: 4}
  robust:
    method: backoff
    confidence: 0.9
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
