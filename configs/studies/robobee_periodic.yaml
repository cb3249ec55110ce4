# The RoboBee-class device's nonlinear steady states in air (quasi-steady aerodynamics,
# vacuum damping) against frequency, at 0 VDC with 50 and 100 VAC.
name: robobee_periodic
description: RoboBee-class device, nonlinear steady states and lift against frequency
device: ../devices/robobee_like.yaml
problem: periodic
settings:
  environment: air
  drives:
    - {dc: 0 V, ac: 50 V}
    - {dc: 0 V, ac: 100 V}
  frequency: {start: 60 Hz, stop: 220 Hz, points: 81}
  continuation: arclength
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  trace_frequency: 120 Hz
