"""The PSNAV family (Mateti Chapter 2): a T-beam driving a clapping wing set."""

from flapopt.devices.psnav import model
from flapopt.devices.psnav.derived import CLAPPING_DERIVED_UNITS, derive_clapping
from flapopt.devices.psnav.schema import ClappingDeviceConfig
from flapopt.devices.registry import DeviceKind, register

CLAPPING = register(DeviceKind(
    name="clapping", family="psnav",
    description="a T-beam pushing a wing rod with two aerofoils on membrane hinges",
    schema=ClappingDeviceConfig, derive=derive_clapping,
    derived_units=CLAPPING_DERIVED_UNITS, build_model=model.build,
    capabilities=frozenset({"thrust"})))
