"""Material properties: Table 3.2.1 (flexure materials) plus the PZT-5H and shim of
Table 3.4.1. Every value can be overridden from a device config (`materials:`)."""

from __future__ import annotations

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class Material:
    """Isotropic material: Young's modulus [Pa], yield strength [Pa] (None when not a
    structural limit in the model), density [kg/m^3]."""

    youngs_modulus: float
    density: float
    yield_strength: float | None = None

    @property
    def yield_strain(self) -> float | None:
        """sigma_y / E, the strain at yield (Table 3.2.1, epsilon_y)."""
        return None if self.yield_strength is None else self.yield_strength / self.youngs_modulus

    def with_overrides(self, **values: float) -> Material:
        """A copy with the given fields replaced."""
        return replace(self, **values)


_GPa, _MPa = 1e9, 1e6

#: Table 3.2.1 (E, sigma_y, rho), Table 3.4.1 (PZT-5H, shim), Table 2.3.1 (Mylar). Keys
#: are config names.
LIBRARY: dict[str, Material] = {
    "PI-2525": Material(2.4 * _GPa, 1420.0, 128.5 * _MPa),
    "Si": Material(190.0 * _GPa, 2300.0, 7000.0 * _MPa),
    "Si3N4": Material(385.0 * _GPa, 3100.0, 14000.0 * _MPa),
    "SUEX": Material(2.8 * _GPa, 1190.0, 86.0 * _MPa),
    "PET": Material(2.8 * _GPa, 1356.0, 79.3 * _MPa),
    "PP": Material(1.4 * _GPa, 855.0, 34.0 * _MPa),
    "Parylene-C": Material(2.8 * _GPa, 1289.0, 55.0 * _MPa),
    "Nylon-66": Material(2.8 * _GPa, 1150.0, 55.0 * _MPa),
    "Ti-13": Material(114.0 * _GPa, 4820.0, 1170.0 * _MPa),
    "Steel-4140": Material(207.0 * _GPa, 7750.0, 1641.0 * _MPa),
    "Al-7075": Material(71.7 * _GPa, 2795.0, 503.0 * _MPa),
    "poly-Si": Material(169.0 * _GPa, 2329.0, 930.0 * _MPa),
    "PZT-5H": Material(63.0 * _GPa, 7500.0),
    # PET film of the PSNAV wings: E of Table 2.3.1, density of biaxially oriented PET
    "Mylar": Material(4.0 * _GPa, 1390.0),
    "shim": Material(2.0 * _GPa, 1600.0),
}
