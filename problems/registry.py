"""The registry of problem kinds: each kind a study's `problem:` can name, its module and,
for a kind that can be evaluated point by point (the inner analysis of a sweep,
sensitivity or tolerance study), the class of its PointAnalysis. Modules are imported by
name when first asked for (a run pays only for the kind it runs), so the registry imports
no kind and no kind imports another."""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from flapopt.results import Result
from flapopt.schema import StrictModel


@runtime_checkable
class ProblemKind(Protocol):
    """What a study's `problem:` names."""

    Settings: type[StrictModel]
    NEEDS_DEVICE: bool

    def check(self, study) -> None: ...

    def solve(self, study) -> Any:
        """Every solver call of the kind: its `<Kind>Solution`, a frozen dataclass of
        what was computed."""

    def report(self, study, solution: Any) -> Result:
        """The summary, tables and figures from the solution alone (no solver call)."""

    def headline(self, summary: dict) -> list[str]: ...


def run_kind(kind: ProblemKind, study) -> Result:
    """A study run by its kind: every solver call (`solve`), then the summary, tables and
    figures from what they computed (`report`)."""
    return kind.report(study, kind.solve(study))


@dataclass(frozen=True)
class KindEntry:
    """One problem kind: its name (`problem:` of a study, and its module in
    flapopt.problems) and, if it has one, its PointAnalysis as 'module:Class'."""

    name: str
    point: str | None = None


ENTRIES: tuple[KindEntry, ...] = (
    KindEntry("static", "linear_point:StaticPoint"),
    KindEntry("freqresp", "linear_point:FrequencyResponsePoint"),
    KindEntry("periodic", "orbit_point:OrbitPoint"),
    KindEntry("simulate"),
    KindEntry("optimize", "optimum_point:OptimumPoint"),
    KindEntry("tbeam_energy"),
    KindEntry("calibrate"),
    KindEntry("sweep"),
    KindEntry("sensitivity"),
    KindEntry("tolerance"),
    KindEntry("kinematics", "kinematics:KinematicsPoint"),
    KindEntry("describing", "describing:DescribingPoint"),
)


class _ByName(Mapping[str, Any]):
    """Objects of flapopt.problems by name, each 'module' or 'module:attribute' imported
    when first asked for."""

    def __init__(self, targets: dict[str, str]):
        self._targets = targets

    def __getitem__(self, name: str) -> Any:
        module, _, attribute = self._targets[name].partition(":")
        found = importlib.import_module(f"flapopt.problems.{module}")
        return getattr(found, attribute) if attribute else found

    def __iter__(self) -> Iterator[str]:
        return iter(self._targets)

    def __len__(self) -> int:
        return len(self._targets)


KINDS: Mapping[str, ProblemKind] = _ByName({entry.name: entry.name for entry in ENTRIES})
"""The problem kinds by name."""

POINT_KINDS: Mapping[str, Any] = _ByName({entry.name: entry.point for entry in ENTRIES
                                          if entry.point is not None})
"""Problem kinds that evaluate one design point -> their PointAnalysis class."""
