# Figs 4.3.4-4.3.5: flap and pitch response of LF1203 to 0 VDC / 5 VAC, air and vacuum.
name: lf1203_freqresp
description: LF1203 linear flap and pitch frequency response (Figs 4.3.4-4.3.5)
device: ../devices/lf1203.yaml
problem: freqresp
settings:
  environments: [air, vacuum]
  frequency: {start: 10 Hz, stop: 200 Hz, points: 1901}
  amplitude: 5 V
  dc_voltage: 0 V
