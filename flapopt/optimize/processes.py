"""Fabrication processes and the thickness limits they impose on design variables.

`suex` is the process of Chapters 3-4: a single SUEX dry film whose thin regions (flexure
hinges, the wing membrane) are set by the 310 nm exposure dose between 20 and 75 um
(Sec. 3.2.5; Sec. 5.1.1: "the thickness range for the thin region is between 20 - 75
um"), and whose full-thickness regions (links, the wing veins of LF1203) are the 250 um
film (Sec. 4.4). Veins may use the thin-region dose too, so a vein lies in 20-250 um.

`parylene_membrane` is the process proposed in Sec. 5.1.1 (Fig. 5.1.1) for the redesign of
Sec. 4.4: a 1 um Parylene C membrane deposited on the SUEX structure. The dissertation
states only the 1 um membrane and the redesign's 30 um veins and 7.5 um pitch hinge; the
other limits are choices, written here:
  - membrane 1-20 um (deposited; thicker than the 20 um SUEX membrane makes no sense);
  - veins 20-250 um (SUEX, as above);
  - flexure and pitch hinges 7.5-75 um: the 20 um SUEX minimum comes from membrane
    perforation over large thin areas (Sec. 5.1.1), which this process removes; 7.5 um is
    the thinnest hinge the redesign specifies.

`pc_mems` is the laser-cut laminate of RoboBee-class devices (not in the dissertation):
the flexure hinges are polyimide films, here 7.5-25 um (the thinnest common polyimide
film to the thickest used for such hinges; an assumption, for the RoboBee-class device).
"""

from __future__ import annotations

from dataclasses import dataclass
from fnmatch import fnmatchcase


@dataclass(frozen=True)
class ThicknessLimit:
    """Bounds [m] on every design variable whose config path matches `pattern`."""

    pattern: str
    lower: float
    upper: float
    reason: str


_um = 1e-6
_SUEX_THIN = (20 * _um, 75 * _um)
_SUEX_VEINS = (20 * _um, 250 * _um)

PROCESSES: dict[str, tuple[ThicknessLimit, ...]] = {
    "suex": (
        ThicknessLimit("flexures.*.thickness", *_SUEX_THIN, "SUEX thin region (Sec. 5.1.1)"),
        ThicknessLimit("wing.pitch_hinge.thickness", *_SUEX_THIN,
                       "SUEX thin region (Sec. 5.1.1)"),
        ThicknessLimit("wing.mass_properties.membrane_thickness", *_SUEX_THIN,
                       "SUEX thin region (Sec. 5.1.1)"),
        ThicknessLimit("wing.mass_properties.vein_thickness", *_SUEX_VEINS,
                       "SUEX thin region to full 250 um film (Sec. 4.4)"),
    ),
    "parylene_membrane": (
        ThicknessLimit("flexures.*.thickness", 7.5 * _um, 75 * _um,
                       "SUEX hinge without perforation limit (assumed, Sec. 5.1.1)"),
        ThicknessLimit("wing.pitch_hinge.thickness", 7.5 * _um, 75 * _um,
                       "SUEX hinge without perforation limit (assumed, Sec. 5.1.1)"),
        ThicknessLimit("wing.mass_properties.membrane_thickness", 1 * _um, 20 * _um,
                       "Parylene C membrane (Sec. 5.1.1)"),
        ThicknessLimit("wing.mass_properties.vein_thickness", *_SUEX_VEINS,
                       "SUEX veins (Sec. 4.4)"),
    ),
    "pc_mems": (
        ThicknessLimit("wing.pitch_hinge.thickness", 7.5 * _um, 25 * _um,
                       "polyimide film of a laser-cut laminate (assumed)"),
    ),
}


def thickness_limit(process: str, path: str) -> ThicknessLimit | None:
    """The process's limit on a design variable, if any."""
    return next((limit for limit in PROCESSES[process] if fnmatchcase(path, limit.pattern)),
                None)
