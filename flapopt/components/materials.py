"""Material properties: Table 3.2.1 (flexure materials) plus the PZT-5H and shim of
Table 3.4.1, and the electrical data of the piezoceramics (permittivity, loss tangent,
coercive field, field limits along and against poling) with their sources. Every value
can be overridden from a device config (`materials:`)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any


@dataclass(frozen=True)
class Material:
    """Isotropic material: Young's modulus [Pa], yield strength [Pa] (None when not a
    structural limit in the model), density [kg/m^3]; for a piezoceramic also its
    electrical data (None where not known): relative permittivity eps_33^T / eps_0, the
    dielectric loss tangent, the coercive field E_c [V/m], the largest field along the
    poling direction [V/m] and the fraction of E_c allowed against it; `source` says where
    the values come from."""

    youngs_modulus: float
    density: float
    yield_strength: float | None = None
    relative_permittivity: float | None = None
    loss_tangent: float | None = None
    coercive_field: float | None = None
    max_field_along_poling: float | None = None
    against_poling_fraction: float | None = None
    source: str = ""

    @property
    def max_field_against_poling(self) -> float | None:
        """The largest field allowed against the poling direction [V/m]: the stated
        fraction of the coercive field."""
        if self.coercive_field is None or self.against_poling_fraction is None:
            return None
        return self.against_poling_fraction * self.coercive_field

    @property
    def yield_strain(self) -> float | None:
        """sigma_y / E, the strain at yield (Table 3.2.1, epsilon_y)."""
        return None if self.yield_strength is None else self.yield_strength / self.youngs_modulus

    def with_overrides(self, **values: Any) -> Material:
        """A copy with the given fields replaced."""
        return replace(self, **values)


_GPa, _MPa, _V_PER_UM = 1e9, 1e6, 1e6

#: the fraction of the coercive field allowed against poling for every ceramic here: under
#: a cyclic drive a ferroelectric starts to depolarise well below E_c — Zhang et al. (IEEE
#: Trans. UFFC 58(2), 2011) measured the allowable ac field of unmodified relaxor crystals
#: at less than half their E_c; half is assumed for the ceramics too (an assumption, not
#: a datasheet value)
AGAINST_POLING_FRACTION = 0.5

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
    # E and rho of Table 3.4.1; the electrical data of a soft PZT-5H (CTS 3203HD typical
    # values: K3T 3800, tan delta 2.0 % at 1 kHz, E_c 8.0 kV/cm measured below 1 Hz); the
    # largest field along poling, 2 V/um, is an assumption: about what biased drives of
    # RoboBee-class PZT-5H bimorphs are run at (some 300 V across 127-135 um plates)
    "PZT-5H": Material(63.0 * _GPa, 7500.0, relative_permittivity=3800.0, loss_tangent=0.020,
                       coercive_field=0.80 * _V_PER_UM, max_field_along_poling=2.0 * _V_PER_UM,
                       against_poling_fraction=AGAINST_POLING_FRACTION,
                       source="Table 3.4.1; CTS 3203HD data sheet (typical values); "
                              "along-poling limit assumed"),
    # a harder PZT-5A (CTS 3195HD typical values: Y11^E 6.7e10 N/m^2, rho 7.8 g/cm^3,
    # K3T 1900, tan delta 1.8 %, E_c 12.0 kV/cm); along-poling limit assumed as for 5H
    "PZT-5A": Material(67.0 * _GPa, 7800.0, relative_permittivity=1900.0, loss_tangent=0.018,
                       coercive_field=1.20 * _V_PER_UM, max_field_along_poling=2.0 * _V_PER_UM,
                       against_poling_fraction=AGAINST_POLING_FRACTION,
                       source="CTS 3195HD data sheet (typical values); along-poling limit "
                              "assumed"),
    # [001]-poled PMN-30PT single crystal: 1 / s11^E = 1 / 52 pm^2/N, rho 8040 kg/m^3,
    # eps33^T / eps0 7800 (Zhang, Jiang, Jiang and Cao 2003, complete matrix of the domain
    # engineered crystal), tan delta 0.5 % (typical of binary crystals; assumed); E_c
    # 2.5 kV/cm (half of PIN-PMN-PT's 5 kV/cm, Zhang et al. 2011); along poling limited
    # to 1 V/um (assumed: the rhombohedral crystal's field-induced phase change sets in at
    # about 1-1.5 V/um along [001])
    "PMN-PT": Material(19.2 * _GPa, 8040.0, relative_permittivity=7800.0, loss_tangent=0.005,
                       coercive_field=0.25 * _V_PER_UM, max_field_along_poling=1.0 * _V_PER_UM,
                       against_poling_fraction=AGAINST_POLING_FRACTION,
                       source="Zhang, Jiang, Jiang & Cao 2003 (PMN-30PT); Zhang et al., "
                              "IEEE Trans. UFFC 58(2) 2011 (E_c); loss tangent and "
                              "along-poling limit assumed"),
    # a unidirectional carbon-fibre/epoxy laminate along its fibres (T300/5208: E_x 181
    # GPa, X 1500 MPa, rho 1.6 g/cm^3; Tsai & Hahn, Introduction to Composite Materials),
    # for a spar that is not cut from the device's film
    "CFRP-T300/5208": Material(181.0 * _GPa, 1600.0, 1500.0 * _MPa,
                               source="Tsai & Hahn, Introduction to Composite Materials "
                                      "(T300/5208 unidirectional, along the fibres)"),
    # PET film of the PSNAV wings: E of Table 2.3.1, density of biaxially oriented PET
    "Mylar": Material(4.0 * _GPa, 1390.0),
    "shim": Material(2.0 * _GPa, 1600.0),
}

#: the properties of a material that are device parameters (overridable, designable),
#: with their SI and display units
PARAMETER_PROPERTIES: dict[str, tuple[str, str]] = {
    "youngs_modulus": ("Pa", "GPa"),
    "density": ("kg/m^3", "kg/m^3"),
    "yield_strength": ("Pa", "MPa"),
    "relative_permittivity": ("", ""),
    "loss_tangent": ("", ""),
    "coercive_field": ("V/m", "V/um"),
    "max_field_along_poling": ("V/m", "V/um"),
    "against_poling_fraction": ("", ""),
}
