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
