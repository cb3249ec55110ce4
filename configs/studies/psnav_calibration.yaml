# PSNAV's inertias calibrated to its two measured resonances (Sec. 2.4: 9.5 and 25.5 Hz).
# The dissertation's SolidWorks inertias are not given; flapopt estimates them from Table
# 2.3.1's geometry and masses (flapopt/devices/psnav/derived.py). With two numbers, two
# quantities are fitted: one inertia factor per coordinate family (flap, pitch), each
# within 0.25-4 of the estimate. Modes are matched by their shape: 9.5 Hz is the mode the
# pitch of aerofoil A dominates (the antisymmetric pitch mode, the one the drive excites),
# 25.5 Hz the mode the flap dominates. Sigmas: 0.5 Hz (assumed reading accuracy of the
# resonance peaks). Zero degrees of freedom: the standard errors are unscaled.
name: psnav_calibration
description: PSNAV inertia factors calibrated to the measured resonances (Sec. 2.4)
device: ../devices/psnav.yaml
problem: calibrate
settings:
  air_model: quasi_steady             # linearised at rest the plate loads add no damping
  parameters:
    - {path: inertia_scale.flap, lower: 0.25, upper: 4.0, transform: log}
    - {path: inertia_scale.pitch, lower: 0.25, upper: 4.0, transform: log}
  measurements:
    - {name: pitch resonance, kind: mode_frequency, coordinate: psi_A, environment: air, value: 9.5 Hz, sigma: 0.5 Hz}
    - {name: flap resonance, kind: mode_frequency, coordinate: phi, environment: air, value: 25.5 Hz, sigma: 0.5 Hz}
