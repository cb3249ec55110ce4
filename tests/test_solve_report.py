"""Every problem kind is `solve` then `report`: a small study of each kind is solved, then
every solver entry point is made to raise, and `report` still gives the summary, tables
and texts that it gives with them (so the report makes no solver call and leaves the
solution as it found it), and `run_kind` is that composition."""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable

import pytest
from flapopt.problems import KINDS, run_kind
from flapopt.problems.registry import ENTRIES, POINT_KINDS

import flapopt as fo
from flapopt.analysis.periodic import PeriodicOrbitSolver
from flapopt.analysis.simulation import PeriodIntegrator
from flapopt.analysis.statics import StaticSolver
from flapopt.optimize.calibration import Calibration
from flapopt.optimize.executors import DaskExecutor, SerialExecutor
from flapopt.optimize.ipopt import Ipopt

from .conftest import ROOT
from .studies import LF07_INERTIA_FIT

STUDIES = ROOT / "configs" / "studies"
DEVICES = ROOT / "configs" / "devices"
STATIC = {"problem": "static", "settings": {"voltage": {"start": "-100 V", "stop": "100 V",
                                                       "step": "100 V"}}}
ORBIT = {"environment": "air", "kinematics": "linearised",
         "drives": [{"dc": "75 V", "ac": "75 V"}], "frequency": "37 Hz",
         "mesh": {"intervals": 20, "degree": 4}}
SMALL_OPTIMUM = {"settings.mesh": {"intervals": 24, "degree": 4},
                 "settings.start": {"start": "40 Hz", "stop": "400 Hz", "points": 21},
                 "settings.multistart": {"starts": 2, "seed": 3, "max_iterations": 4},
                 "settings.pareto": {"points": 2, "lowest": 0.8}}


LF07, LF1203 = DEVICES / "lf07.yaml", DEVICES / "lf1203.yaml"
TOLERANCE = {"analysis": STATIC, "outputs": ["phi_pp_deg"], "samples": 8, "seed": 5,
             "sobol": {"samples": 8},
             "tolerances": [{"path": "actuator.free_length", "sigma": "0.05 mm"},
                            {"path": "flexures.O.width", "distribution": "uniform",
                             "half_width": "2 %"}]}

#: a small study of every kind (a few seconds each, built when its test runs), by a name
#: that starts with the kind's
STUDY_OF: dict[str, Callable[[], fo.Study]] = {
    "static": lambda: fo.build_study("static", STATIC["settings"], device=LF07),
    "freqresp": lambda: fo.load_study(STUDIES / "lf07_freqresp.yaml"),  # compare:
    "freqresp_periodic": lambda: fo.load_study(STUDIES / "psnav_freqresp.yaml"),
    "periodic": lambda: fo.load_study(STUDIES / "lf1203_periodic.yaml", {
        "settings.frequency.points": 9, "settings.mesh.intervals": 20}),
    "periodic_variants": lambda: fo.load_study(STUDIES / "redesign.yaml", {
        "settings.frequency": {"start": "120 Hz", "stop": "126 Hz", "points": 3},
        "settings.drives": [{"dc": "0 V", "ac": "150 V"}], "settings.mesh.intervals": 20}),
    "periodic_single": lambda: fo.build_study("periodic", ORBIT, device=LF1203),
    "simulate": lambda: fo.load_study(STUDIES / "lf1203_simulate.yaml", {
        "settings.frequency.points": 2, "settings.max_periods": 20}),
    "optimize": lambda: fo.load_study(STUDIES / "max_lift_per_weight.yaml", SMALL_OPTIMUM),
    "tbeam_energy": lambda: fo.load_study(STUDIES / "tbeam_energy.yaml",
                                          {"settings.curve_points": 4}),
    "calibrate": lambda: fo.build_study("calibrate", LF07_INERTIA_FIT, device=LF07),
    "sweep": lambda: fo.load_study(STUDIES / "appendix_b1_kinematics_lab.yaml", {
        "settings.over": [{"path": "transmission.crank_length", "start": "0.2 mm",
                           "stop": "1 mm", "num": 5},
                          {"path": "transmission.coupler_link_length",
                           "values": ["2 mm", "3 mm"]}]}),
    "sensitivity": lambda: fo.build_study("sensitivity", {"analysis": STATIC},
                                          device=LF1203),
    "tolerance": lambda: fo.build_study("tolerance", TOLERANCE, device=LF1203),
    "kinematics": lambda: fo.load_study(STUDIES / "appendix_b1_phi_of_x.yaml"),
    "describing": lambda: fo.build_study("describing", {"drive": {"dc": "75 V",
                                                                  "ac": "75 V"}},
                                         device=LF1203),
}


def _refuse(*_args, **_kwargs):
    raise AssertionError("a solver was called by report")


def _without_solvers(monkeypatch) -> None:
    """Every entry point of a solve raises: orbits (Newton), equilibria, CVODES, IPOPT,
    least squares, the T-beam NLP, the executors of plans and every point analysis."""
    from flapopt.problems.tbeam_energy import EnergyProblem

    for owner, names in ((PeriodicOrbitSolver, ("solve", "solve_from_rest", "monodromy")),
                         (StaticSolver, ("solve", "sweep")),
                         (PeriodIntegrator, ("run", "to_steady_state", "monodromy",
                                             "closure_error")),
                         (Ipopt, ("run",)), (Calibration, ("fit",)),
                         (EnergyProblem, ("solve",)),
                         (SerialExecutor, ("map", "run")), (DaskExecutor, ("map", "run")),
                         *((POINT_KINDS[kind], ("evaluate",)) for kind in POINT_KINDS)):
        for name in names:
            monkeypatch.setattr(owner, name, _refuse)


def _written(result) -> tuple[str, dict, dict]:
    """What a Result writes, as text: summary, tables, texts."""
    tables = {name: (list(header), [list(row) for row in rows])
              for name, (header, rows) in result.tables.items()}
    return (json.dumps(result.summary, default=repr), json.loads(json.dumps(
        tables, default=repr)), dict(result.texts))


def test_every_kind_is_solve_then_report_and_keeps_no_run():
    for entry in ENTRIES:
        kind = KINDS[entry.name]
        assert callable(kind.solve) and callable(kind.report), entry.name
        assert not hasattr(kind, "run"), entry.name
        solution_class = kind.solve.__annotations__["return"]
        assert solution_class.endswith("Solution"), entry.name
        assert dataclasses.is_dataclass(getattr(kind, solution_class))
        assert getattr(kind, solution_class).__dataclass_params__.frozen, entry.name
    assert {e.name for e in ENTRIES} <= set(STUDY_OF)


@pytest.mark.parametrize("case", sorted(STUDY_OF))
def test_report_needs_no_solver(case, monkeypatch):
    study = STUDY_OF[case]()
    assert case.startswith(study.problem)
    kind = KINDS[study.problem]
    solution = kind.solve(study)
    expected = _written(kind.report(study, solution))
    with monkeypatch.context() as patched:
        _without_solvers(patched)
        assert _written(kind.report(study, solution)) == expected
        try:   # the patches bite: the study solved again raises, or fails
            unsolved = _written(run_kind(kind, study))
        except AssertionError as refused:
            assert "a solver was called" in str(refused)
        else:
            assert unsolved != expected


def test_run_kind_is_report_of_solve(monkeypatch):
    study = STUDY_OF["static"]()
    kind = KINDS["static"]
    solved = []
    monkeypatch.setattr(kind, "solve", lambda s: solved.append(s) or "the solution")
    monkeypatch.setattr(kind, "report", lambda s, solution: (s, solution))
    assert run_kind(kind, study) == (study, "the solution")
    assert solved == [study]
