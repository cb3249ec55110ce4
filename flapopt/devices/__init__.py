"""Device kinds, one sub-package per family, registered once (see `registry`):

- `lionfly`: the LionFly devices of Chapters 3-4, `model: slider_rocker` (LF07) and
  `model: flap_pitch` (LF1203, the Sec. 4.4 redesign);
- `psnav`: the clapping-wing PSNAV of Chapter 2, `model: clapping`;
- `robobee`: RoboBee-class flap-pitch devices given by lumped actuator and transmission
  values, `model: lumped_flap_pitch` (constant-ratio or polynomial transmission).

A new kind is a family package that registers a `DeviceKind` (its schema, derived
quantities with units, model builder and capabilities) and an import line here."""

from flapopt.devices import lionfly, psnav, robobee  # noqa: E402, I001 - their kinds register
from flapopt.devices.registry import DeviceKind, kind_of, kinds, register, schema_for

__all__ = ["DeviceKind", "kind_of", "kinds", "lionfly", "psnav", "register", "robobee",
           "schema_for"]
