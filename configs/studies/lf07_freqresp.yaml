# Figs 3.4.4-3.4.5: flap and actuator response of LF07, air and vacuum.
name: lf07_freqresp
description: LF07 linear flap and actuator frequency response (Figs 3.4.4-3.4.5)
device: ../devices/lf07.yaml
problem: freqresp
settings:
  environments: [air, vacuum]
  frequency: {start: 10 Hz, stop: 200 Hz, points: 1901}
  amplitude: 10 V
  dc_voltage: 0 V
  # the measured numbers of Sec. 3.4.2, and the device calibrated to them by the
  # lf07_calibration study beside the uncalibrated (faithful) reading
  reference:
    resonances_hz: [50 Hz]             # the measured resonance (the X/V zero, 53 Hz, is
                                       # set beside each actuator_zero_hz in the note)
  compare:
    calibrated: ../../results/lf07_calibration/calibrated_device.yaml
