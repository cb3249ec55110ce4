# Fabrication tolerances of LF1203 (Sec. 4.3 device, Sec. 5.1.1-style SUEX process): the
# spread of the flap resonance, the flap amplitude and the lift at the 75 VDC / 75 VAC,
# 37 Hz operating point of Figs 4.3.6-4.3.8, and which tolerance is to blame (Sobol).
# The tolerances are stated, not measured (the dissertation gives none):
#  - SUEX film thickness, flexures O, A, B: sigma 0.5 um (2 % of 24.7 um, the spread of
#    laminated dry film across a wafer); the pitch hinge, whose 25.74 um is a measured mean
#    of a thinned film, sigma 1 um (4 %). Treated as independent hinge to hinge (a film
#    thickness common to all three hinges would be a single, correlated tolerance).
#  - widths, defined by photolithography of mm-wide features: sigma 10 um.
#  - the initial flap angle phi_0, set by hand when the wing is bonded: sigma 2 deg.
#  - the actuator's free length, set where the bimorph is clamped: sigma 0.1 mm.
# The spec is that of a device driven at a fixed 37 Hz: its flap resonance within
# 35.5-37.5 Hz of the nominal 36.5 Hz, and at least 10 uN of mean lift.
name: lf1203_tolerances
description: LF1203 spread of resonance and lift over fabrication tolerances; Sobol ranking
device: ../devices/lf1203.yaml
problem: tolerance
settings:
  analysis:
    - problem: periodic
      settings:
        environment: air
        kinematics: linearised
        drives: [{dc: 75 V, ac: 75 V}]
        frequency: 37 Hz
        mesh: {intervals: 40, degree: 4}
    - problem: freqresp
      settings:
        environments: [air]
        kinematics: linearised
        frequency: {start: 10 Hz, stop: 200 Hz}
  outputs: [air.flap_resonance_hz, mean_lift_uN, lift_to_weight, phi_pp_deg, psi_pp_deg,
            peak_bending_ratio]
  tolerances:
    - {path: flexures.O.thickness, sigma: 0.5 um, why: SUEX film thickness}
    - {path: flexures.A.thickness, sigma: 0.5 um, why: SUEX film thickness}
    - {path: flexures.B.thickness, sigma: 0.5 um, why: SUEX film thickness}
    - {path: wing.pitch_hinge.thickness, sigma: 1 um, why: thinned pitch-hinge film}
    - {path: flexures.O.width, sigma: 10 um, why: photolithography}
    - {path: wing.pitch_hinge.width, sigma: 10 um, why: photolithography}
    - {path: transmission.initial_flap_angle, sigma: 2 deg, why: wing bonded by hand}
    - {path: actuator.free_length, sigma: 0.1 mm, why: bimorph clamping position}
  samples: 256
  seed: 1
  sobol: {samples: 128}
  spec:
    - {output: air.flap_resonance_hz, min: 35.5, max: 37.5}
    - {output: mean_lift_uN, min: 10.0}
