# The dissertation's method (Sec. 4.3.1) on the lf1203_periodic case: time-step from rest
# to steady state at each frequency. Compare with results/lf1203_periodic.
name: lf1203_simulate
description: LF1203 at 75 VDC / 75 VAC, time-stepped from rest to steady state
device: ../devices/lf1203.yaml
problem: simulate
settings:
  environment: air
  kinematics: linearised
  drives:
    - {dc: 75 V, ac: 75 V}
  frequency: {start: 30 Hz, stop: 45 Hz, points: 16}
  steady_tolerance: 1.0e-8
