# Figs 3.4.4-3.4.5 with the mechanism linearised about the as-fabricated flat state
# (kinematics: linearised, the second-order expansion of (3.11) at phi = 0, x = 0 with its
# prestress). lf07_freqresp.yaml linearises the full model at its 0 V equilibrium (3.2 deg),
# where the preloaded linkage is softer: 33.9 Hz against the measured 50 Hz. Here the
# resonance and the X/V zero come out near the measured 50 and 53 Hz, but the static
# gains do not (see the note on issue 3): neither reading reproduces all of Sec. 3.4.2.
name: lf07_freqresp_linear
description: LF07 frequency response, mechanism linearised about the flat state
device: ../devices/lf07.yaml
problem: freqresp
settings:
  environments: [air, vacuum]
  frequency: {start: 10 Hz, stop: 200 Hz, points: 1901}
  amplitude: 10 V
  dc_voltage: 0 V
  kinematics: linearised
  reference:
    resonances_hz: [50 Hz]
