# Lift per weight of the RoboBee-class device: the pitch-hinge thickness, the drive
# frequency and the AC voltage, with the orbit inside the NLP. The device provides the
# pitch hinge's bending, the stroke and the pitch limits (it has no slider-rocker, so no
# buckling, assembly or dead-point constraint); the voltage is bounded by its rating.
name: robobee_optimize
description: RoboBee-class device, lift-to-weight optimum over pitch hinge, frequency and voltage
device: ../devices/robobee_like.yaml
problem: optimize
settings:
  environment: air
  drive: {dc: 0 V, ac: 100 V}
  frequency: 120 Hz
  objective: lift_per_weight
  process: pc_mems                   # laser-cut laminate, polyimide hinges 7.5-25 um (assumed)
  design:
    - {path: wing.pitch_hinge.thickness, lower: 7.5 um, upper: 25 um, transform: log}
    - {path: drive.frequency, lower: 60 Hz, upper: 250 Hz}
    - {path: drive.ac, lower: 10 V, upper: 250 V}
  limits:
    yield_safety_factor: 1.5
    max_flap_pp: 120 deg               # validity of the quasi-steady model (stroke)
    max_pitch: 60 deg                  # |psi|: quasi-steady C_N(alpha) of (4.30)
  mesh: {intervals: 60, degree: 4, scheme: legendre}   # 40 x 4 closes to 3e-5 only: above the 1e-5 of verification
  start: {start: 60 Hz, stop: 250 Hz, points: 39}
  multistart: {starts: 4, seed: 1}
