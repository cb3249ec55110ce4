# LF07 calibrated to the five numbers of Sec. 3.4.2 / Table 3.4.3. Fitted are only the
# quantities the text leaves uncertain, within bounds stated here and not widened to fit:
#  - x_ref (transmission.actuator_reference_position), set by bonding and never measured:
#    50-150 um around the nominal 98 um (the bonding places the bimorph tip by hand under a
#    microscope; +-50 um is the assumed placement error);
#  - the wing's CAD inertia J_w (1.80 g mm^2): a factor 0.5-2 (the CAD model's density and
#    the glue are unknown);
#  - not fitted: the hinge thicknesses. Fitting hinge A's within its tolerance (32.43 +- 3
#    um, assumed) as well gives the same chi-square (2.064): it goes to its bound and
#    forms, with x_ref, a combination these data cannot identify (the study reports such
#    combinations); so it stays at Table 3.4.2's value.
# Sigmas: 5 % of each measured value (the five numbers agree with one another only to
# about 5 % under any linear two-coordinate model). The amplification 0.244 deg/um is
# nearly the ratio of the two gains (7.3 / 31.24 = 0.234): a check, not fitted.
name: lf07_calibration
description: LF07 calibrated to its static gains, resonance and actuator zero (Sec. 3.4.2)
device: ../devices/lf07.yaml
problem: calibrate
settings:
  kinematics: exact
  air_model: tuned_damping            # the linear air model of Sec. 3.4.2
  parameters:
    - {path: transmission.actuator_reference_position, lower: 50 um, upper: 150 um}
    - {path: wing.mass_properties.inertia_yy, lower: 0.9 g*mm^2, upper: 3.6 g*mm^2, transform: log}
  measurements:
    - {name: flap gain, kind: static_flap_gain, environment: air, value: 7.3 deg/kV, sigma: 0.365 deg/kV}
    - {name: actuator gain, kind: static_actuator_gain, environment: air, value: 31.24 um/kV, sigma: 1.562 um/kV}
    - {name: resonance, kind: resonance, environment: air, output: phi, value: 50 Hz, sigma: 2.5 Hz}
    - {name: actuator zero, kind: antiresonance, environment: air, output: x, value: 53 Hz, sigma: 2.65 Hz}
    - {name: amplification, kind: amplification, environment: air, value: 0.244 deg/um, sigma: 0.0122 deg/um, role: check}
  multistart: {starts: 4, seed: 1}
