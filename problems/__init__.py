"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and is a
`ProblemKind`: a `Settings` schema, `check(study)` for the checks that need the device
(run before anything is computed), `run(study) -> Result` (the summary, tables and
figures, written by `flapopt.results.write_result` and nothing else) and
`headline(summary)`, the lines for the terminal. A kind that needs no device file sets
`NEEDS_DEVICE = False`."""

from __future__ import annotations

if __name__ != "flapopt.problems":  # pragma: no cover - a guard against a second copy
    raise ImportError("the problem kinds are the package flapopt.problems; import them under "
                      "that name, not as 'problems'")

from typing import Protocol, runtime_checkable  # noqa: E402

from flapopt.problems import (  # noqa: E402
    calibrate,
    describing,
    freqresp,
    kinematics,
    optimize,
    periodic,
    sensitivity,
    simulate,
    static,
    sweep,
    tbeam_energy,
    tolerance,
)

from flapopt.results import Result  # noqa: E402
from flapopt.schema import StrictModel  # noqa: E402


@runtime_checkable
class ProblemKind(Protocol):
    """What a study's `problem:` names."""

    Settings: type[StrictModel]
    NEEDS_DEVICE: bool

    def check(self, study) -> None: ...

    def run(self, study) -> Result: ...

    def headline(self, summary: dict) -> list[str]: ...


KINDS: dict[str, ProblemKind] = {
    "static": static, "freqresp": freqresp, "periodic": periodic, "simulate": simulate,
    "optimize": optimize, "tbeam_energy": tbeam_energy, "calibrate": calibrate,
    "sweep": sweep, "sensitivity": sensitivity,
    "tolerance": tolerance, "kinematics": kinematics,
    "describing": describing}
