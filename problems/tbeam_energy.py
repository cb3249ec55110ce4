"""T-beam energy optimisation (Sec. 2.2.1, Fig. 2.2.3): the web thickness b and flange
thickness t that maximise the mechanical energy E = u F (free tip displacement times
blocking force) of a clamped T-beam of given length, height and width, and the curve of
the largest energy against web thickness with its optimal flange thickness."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from flapopt import interrupts, plots
from flapopt.blas_threads import pin_solver_threads
from flapopt.components import tbeam
from flapopt.console import progress_over
from flapopt.results import Result, SolverError
from flapopt.schema import ElectricField, Length, Modulus, PiezoCoefficient, StrictModel

NEEDS_DEVICE = False


def check(study) -> None:
    """Nothing to check against a device: the settings are the whole input."""




class Material(StrictModel):
    """Piezoceramic of the beam; defaults: PZT-5H of Table A.1.2."""

    youngs_modulus: Modulus = 64e9
    d31: PiezoCoefficient = -265e-12
    relative_permittivity: Annotated[float, Field(gt=0)] = 3400.0
    """Relative permittivity eps_33 / eps_0, which with the modulus and d31 gives the coupling
    k31^2."""


class Beam(StrictModel):
    width: Length
    reference_web_thickness: Length | None = None
    reference_flange_thickness: Length | None = None


class Settings(StrictModel):
    """`field` is the drive across the active region; `electromechanical_coupling` adds
    the k31^2 stiffening of Table A.1.1's I_3,eff."""

    length: Length
    height: Length
    field: ElectricField
    actuation: Literal["web", "dual_flange", "single_flange"] = "web"
    """The active region the field drives: the `web`, both flanges (`dual_flange`) or one flange
    (`single_flange`)."""
    electromechanical_coupling: bool = True
    material: Material = Material()
    """The piezoceramic of the beam."""
    beams: Annotated[dict[str, Beam], Field(min_length=1)]
    """The beams optimised, by name, each of its own width."""
    curve_points: Annotated[int, Field(ge=3, le=2000)] = 60
    """Web thicknesses of each beam's energy curve, evenly spaced from 2 % to 98 % of its width."""


class EnergyProblem:
    """max_{b, t} E(b, t; s) by IPOPT, built once with the width s and the bounds on b as
    parameters (b, t in micrometres for scaling)."""

    def __init__(self, s: Settings):
        b_um, t_um = ca.MX.sym("b_um"), ca.MX.sym("t_um")
        width = ca.MX.sym("s")
        m = s.material
        coupling = tbeam.coupling_factor(m.youngs_modulus, m.d31,
                                         m.relative_permittivity * tbeam.VACUUM_PERMITTIVITY)
        b, t = b_um * 1e-6, t_um * 1e-6
        stiffness = m.youngs_modulus * tbeam.effective_moment(
            s.actuation, width, s.height, b, t,
            coupling if s.electromechanical_coupling else 0.0)
        moment = tbeam.moment_per_volt(s.actuation, width, s.height, b, t, m.youngs_modulus,
                                       m.d31)
        field_height = s.height if s.actuation == "web" else t
        energy = tbeam.mechanical_energy(moment, s.field * field_height, s.length, stiffness)
        self.energy = ca.Function("energy", [b_um, t_um, width], [energy])
        pin_solver_threads()   # as every IPOPT of flapopt's: the same path on any machine
        self.solver = ca.nlpsol("tbeam", "ipopt", {
            "x": ca.vertcat(b_um, t_um), "p": width, "f": -energy * 1e6},
            {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
             "ipopt.tol": 1e-12})
        self.height_um = s.height * 1e6

    def solve(self, width: float, web_um: float | None = None) -> tuple[float, float, float]:
        """(b, t [um], E [J]) at the optimum; with `web_um` given, b is fixed there."""
        s_um = width * 1e6
        lb = [web_um if web_um is not None else 1e-3 * s_um, 1e-3 * self.height_um]
        ub = [web_um if web_um is not None else 0.999 * s_um, 0.999 * self.height_um]
        x0 = [web_um if web_um is not None else 0.3 * s_um, 0.3 * self.height_um]
        result = self.solver(x0=x0, lbx=lb, ubx=ub, p=width)
        interrupts.check()
        status = self.solver.stats()["return_status"]
        if not self.solver.stats()["success"]:
            raise SolverError(f"T-beam energy optimisation failed: {status}")
        b, t = (float(v) for v in np.asarray(result["x"]).ravel())
        return b, t, float(self.energy(b, t, width))


@dataclass(frozen=True)
class BeamOptimum:
    """One beam's optimum and its energy curve."""

    web_thickness_um: float
    """The optimal web thickness b [um]."""
    flange_thickness_um: float
    """The optimal flange thickness t [um]."""
    energy: float
    """The largest mechanical energy E [J]."""
    curve: list[tuple[float, float, float]]
    """(web thickness [um], optimal flange thickness [um], largest energy [J]) at each web
    thickness of the curve."""


@dataclass(frozen=True)
class TbeamEnergySolution:
    """What a tbeam_energy study computed: each beam's optimum and energy curve, by name."""

    beams: dict[str, BeamOptimum]


def solve(study) -> TbeamEnergySolution:
    """Each beam's optimum, then its largest energy at each web thickness of the curve."""
    s = study.settings
    problem = EnergyProblem(s)
    beams = {}
    for name, beam in s.beams.items():
        b, t, energy = problem.solve(beam.width)
        webs = np.linspace(0.02, 0.98, s.curve_points) * beam.width * 1e6
        curve = [(web, *problem.solve(beam.width, web)[1:])
                 for web in progress_over(webs, f"{name} curve", "web")]
        beams[name] = BeamOptimum(b, t, energy, curve)
    return TbeamEnergySolution(beams)


def report(study, solution: TbeamEnergySolution) -> Result:
    """The summary, energy_curve.csv and energy_curve.png."""
    s = study.settings
    beams = {}
    for name, beam in s.beams.items():
        optimum = solution.beams[name]
        b, t = optimum.web_thickness_um, optimum.flange_thickness_um
        entry = {"width_um": beam.width * 1e6, "optimal_web_thickness_um": b,
                 "optimal_flange_thickness_um": t, "max_energy_uJ": optimum.energy * 1e6,
                 "web_ratio": b / (beam.width * 1e6), "flange_ratio": t / (s.height * 1e6)}
        for key, reference in (("optimal_web_thickness_um", beam.reference_web_thickness),
                               ("optimal_flange_thickness_um", beam.reference_flange_thickness)):
            if reference is not None:
                entry.setdefault("reference", {})[key] = {
                    "reference": reference * 1e6,
                    "relative_difference": entry[key] / (reference * 1e6) - 1}
        beams[name] = entry
    curves = {name: optimum.curve for name, optimum in solution.beams.items()}
    summary = {"study": study.name, "problem": "tbeam_energy", "actuation": s.actuation,
               "length_mm": s.length * 1e3, "height_mm": s.height * 1e3,
               "field_V_per_um": s.field * 1e-6,
               "electromechanical_coupling": s.electromechanical_coupling, "beams": beams}
    result = Result(summary)
    result.table("energy_curve.csv", ["beam", "web_thickness_um",
                                       "optimal_flange_thickness_um", "max_energy_uJ"],
                  [[name, web, t, e * 1e6] for name, rows in curves.items()
                   for web, t, e in rows])
    result.figure("energy_curve.png", _curve_figure(study, curves, beams))
    return result


def _curve_figure(study, curves: dict, beams: dict):
    """Fig. 2.2.3: largest energy against web thickness (solid) and the optimal flange
    thickness (dashed, right axis)."""
    fig, axes = plots.figure(1, height=3.6)
    energy_axis = axes[0]
    flange_axis = energy_axis.twinx()
    for (name, rows), color in zip(curves.items(), plots.cycle(), strict=False):
        data = np.array(rows)
        energy_axis.plot(data[:, 0], data[:, 2] * 1e6, color=color, label=f"E_MECH, {name}")
        flange_axis.plot(data[:, 0], data[:, 1], color=color, ls="--",
                         label=f"optimal t, {name}")
        best = beams[name]
        energy_axis.plot(best["optimal_web_thickness_um"], best["max_energy_uJ"], "o",
                         color=color)
    energy_axis.set_xlabel("web thickness b (um)")
    energy_axis.set_ylabel("max mechanical energy (uJ)")
    flange_axis.set_ylabel("optimal flange thickness t (um)")
    flange_axis.legend(fontsize=8, loc="lower right")
    s = study.settings
    plots.finish(fig, f"T-beam energy, L = {s.length * 1e3:g} mm, h = {s.height * 1e3:g} mm, "
                      f"{s.field * 1e-6:g} V/um ({s.actuation})")
    return fig


def headline(summary: dict) -> list[str]:
    return [f"{name}: b = {b['optimal_web_thickness_um']:.1f} um, t = "
            f"{b['optimal_flange_thickness_um']:.1f} um, E = {b['max_energy_uJ']:.3f} uJ"
            for name, b in summary["beams"].items()]
