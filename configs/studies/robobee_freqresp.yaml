# The RoboBee-class device: modes and linear responses per volt in vacuum and air. In air
# the quasi-steady aerodynamics (air_model: quasi_steady) are quadratic in the rates, so
# linearised at rest they add only their added inertia; the damping is the vacuum one.
# Set `locked: [psi]` to hold the pitch: the vacuum flap mode is then the closed form
# sqrt((k_a/T^2 + k_t)/(J + m_a/T^2)) / (2 pi) = 180.7 Hz (tests/test_robobee.py).
name: robobee_freqresp
description: RoboBee-class device, modes and responses in vacuum and air
device: ../devices/robobee_like.yaml
problem: freqresp
settings:
  environments: [air, vacuum]
  air_model: quasi_steady
  frequency: {start: 20 Hz, stop: 400 Hz, points: 761}
