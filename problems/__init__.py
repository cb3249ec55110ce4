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

import importlib  # noqa: E402
from collections.abc import Iterator, Mapping  # noqa: E402
from typing import Protocol, runtime_checkable  # noqa: E402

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


class _Kinds(Mapping[str, ProblemKind]):
    """The problem kinds by name, each module imported when first asked for (a run pays
    only for the kind it runs)."""

    def __init__(self, names: tuple[str, ...]):
        self._names = names

    def __getitem__(self, name: str) -> ProblemKind:
        if name not in self._names:
            raise KeyError(name)
        return importlib.import_module(f"flapopt.problems.{name}")

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


KINDS: Mapping[str, ProblemKind] = _Kinds((
    "static", "freqresp", "periodic", "simulate", "optimize", "tbeam_energy", "calibrate",
    "sweep", "sensitivity", "tolerance", "kinematics", "describing"))
