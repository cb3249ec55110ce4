# Figs 4.3.6-4.3.8: LF1203 in air at 75 VDC with 25 and 75 VAC, 30-45 Hz.
name: lf1203_periodic
description: LF1203 nonlinear periodic steady state against frequency (Figs 4.3.6-4.3.8)
device: ../devices/lf1203.yaml
problem: periodic
settings:
  environment: air
  kinematics: linearised  # the dissertation's model (Sec. 4.2.2): k_phi and a at the initial angle
  drives:
    - {dc: 75 V, ac: 25 V}
    - {dc: 75 V, ac: 75 V}
  frequency: {start: 30 Hz, stop: 45 Hz, points: 61}
  continuation: arclength
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  floquet: collocation
  trace_frequency: 37 Hz
