# As lf1203_periodic, with the full slider-rocker kinematics instead of the linearised transmission.
name: lf1203_periodic_nonlinear
description: LF1203 periodic steady state with the nonlinear slider-rocker kinematics (folds)
device: ../devices/lf1203.yaml
problem: periodic
settings:
  environment: air
  kinematics: exact           # full kinematics phi(x): softening near the toggle angle
  drives:
    - {dc: 75 V, ac: 25 V}
    - {dc: 75 V, ac: 75 V}
  frequency: {start: 30 Hz, stop: 45 Hz, points: 61}
  continuation: arclength
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  floquet: collocation
  trace_frequency: 37 Hz
