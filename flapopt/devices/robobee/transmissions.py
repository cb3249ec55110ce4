"""The lumped transmissions by their `kind`: each a module with its schema, `derive(cfg,
p)` and `position(cfg, P, phi, kinematics)` -> x(phi). A new one is a module and a line
here (and in the schema's union)."""

from flapopt.devices.robobee import polynomial, ratio

TRANSMISSIONS = {"ratio": ratio, "polynomial": polynomial}
