# Sec. 2.4: the PSNAV driven from 1 to 30 Hz. Linear: modes and responses per volt (air
# and vacuum; the quasi-steady loads are quadratic in the velocity, so the linear model
# is the same in both). Nonlinear: steady states at 0.7 V/um amplitude with a 0.1 V/um
# bias across the 1 mm web (700 VAC, 100 VDC) and their mean thrust. Measured: resonances
# near 9.5 and 25.5 Hz, thrust 0.21 mN at 9.5 Hz and 1.34 mN at 25.5 Hz.
name: psnav_freqresp
description: PSNAV modes, linear responses and thrust against frequency (Sec. 2.4)
device: ../devices/psnav.yaml
problem: freqresp
settings:
  environments: [air, vacuum]
  # the PSNAV has no tuned air damping: in air, the plate loads with its structural
  # damping (linearised at rest they add no damping: air and vacuum responses coincide)
  air_model: quasi_steady
  frequency: {start: 1 Hz, stop: 40 Hz, points: 391}
  amplitude: 700 V
  dc_voltage: 100 V
  periodic:
    drives:
      - {dc: 100 V, ac: 700 V}
    # natural continuation on the grid: below ~5 Hz the lightly damped pitch modes give
    # superharmonic resonances (k f near 13-14 Hz) whose loops arclength would follow
    frequency: {start: 3 Hz, stop: 40 Hz, points: 75}
    continuation: natural
    mesh: {intervals: 40, degree: 4, scheme: legendre}
  reference:
    resonances_hz: [9.5 Hz, 25.5 Hz]
    thrust:
      - {frequency: 9.5 Hz, thrust: 0.21 mN}
      - {frequency: 25.5 Hz, thrust: 1.34 mN}
