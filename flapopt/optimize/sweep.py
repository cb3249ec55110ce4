"""The sweep engine: evaluate one analysis at many design points, each warm-started from
a neighbour's solution, with the exact sensitivities of its outputs at every point.

A `Plan` is the list of points (coordinates by path: device config paths, or
drive.frequency / drive.dc / drive.ac) in the order they are evaluated, and for each the
point whose solution starts it. A grid plan walks the full grid in boustrophedon order
(the last axis runs forward, then back), so consecutive points are neighbours and the walk
is a continuation in the swept parameters; a sample plan (Monte-Carlo, Sobol) starts every
sample from the nominal design, evaluated first.

A `PointAnalysis` (one per inner problem kind, e.g. `problems.periodic`) evaluates one
point of a device: its outputs, their sensitivities, its status, and the solution that
warm-starts the next point. A point that fails from its neighbour's solution is retried
from a cold start; a point that fails from both is recorded with its status and the sweep
goes on.

An executor (`flapopt.optimize.executors`) runs the plan's chunks of neighbouring points
(a grid line, or a block of samples), in this process or on Dask workers."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from flapopt import interrupts

if TYPE_CHECKING:    # a type only: the engine never loads devices
    from flapopt.device import Device

#: most points one sweep or sampling study may ask for
MAX_POINTS = 100_000


@dataclass(frozen=True)
class Axis:
    """One swept quantity: its path, its values (SI floats for a quantity, the YAML values
    themselves for a non-numeric config entry) and its SI unit ('' when it has none)."""

    path: str
    values: tuple[Any, ...]
    unit: str = ""

    @property
    def numeric(self) -> bool:
        return all(isinstance(v, float) for v in self.values)


@dataclass(frozen=True)
class Plan:
    """Points in evaluation order; `warm_from[k]` is the index of the point whose solution
    starts point k (None: cold start); `grid_index[k]` its place in the grid (None for
    samples); `chunks` the runs of consecutive points an executor keeps together."""

    points: tuple[dict[str, Any], ...]
    warm_from: tuple[int | None, ...]
    grid_index: tuple[tuple[int, ...] | None, ...]
    chunks: tuple[range, ...]
    axes: tuple[Axis, ...] = ()
    seeds: tuple[int, ...] = ()      # chunks run before the others (their warm sources)

    def __len__(self) -> int:
        return len(self.points)


def grid_plan(axes: Sequence[Axis], chunk_size: int | None = None) -> Plan:
    """The full grid of the axes in boustrophedon order, in chunks of `chunk_size`
    consecutive points (default: a line along the last axis); within a chunk each point
    is warm-started from the one before it (a grid neighbour), and the first point of a
    chunk starts cold, so that chunks are independent and any executor gives the same
    result."""
    shape = [len(a.values) for a in axes]
    order: list[tuple[int, ...]] = []
    for k, outer in enumerate(itertools.product(*(range(n) for n in shape[:-1]))):
        last = range(shape[-1]) if k % 2 == 0 else range(shape[-1] - 1, -1, -1)
        order += [(*outer, j) for j in last]
    points = tuple({a.path: a.values[i] for a, i in zip(axes, index, strict=True)}
                   for index in order)
    size = chunk_size or shape[-1]
    chunks = tuple(range(s, min(s + size, len(order))) for s in range(0, len(order), size))
    warm: list[int | None] = [k - 1 for k in range(len(order))]
    for chunk in chunks:
        warm[chunk.start] = None
    return Plan(points, tuple(warm), tuple(order), chunks, tuple(axes))


def sample_plan(nominal: dict[str, Any], samples: Sequence[dict[str, Any]],
                chunk: int = 16) -> Plan:
    """The nominal design first, then every sample warm-started from it."""
    points = (dict(nominal), *(dict(s) for s in samples))
    warm = (None, *([0] * len(samples)))
    chunks = (range(0, 1), *(range(s, min(s + chunk, len(points)))
                             for s in range(1, len(points), chunk)))
    return Plan(points, warm, (None,) * len(points), chunks, seeds=(0,))


@dataclass
class PointOutcome:
    """What an analysis found at one point. `outputs` in the units the analysis declares
    (None where not computed); `sensitivities[output][path]` in the output's unit per SI
    unit of the parameter; `flags` name what qualifies the point (e.g. 'near_fold', whose
    sensitivities are not reported); `warm` the solution a neighbour starts from."""

    ok: bool
    status: str
    outputs: dict[str, float | None]
    sensitivities: dict[str, dict[str, float | None]] = field(default_factory=dict)
    flags: list[str] = field(default_factory=list)
    details: dict[str, Any] = field(default_factory=dict)
    warm: Any = None


class PointAnalysis(Protocol):
    """One inner problem kind's evaluation of one design point. `UNUSED_SETTINGS`: the
    settings of its kind that a point does not use (refused when a study gives them)."""

    UNUSED_SETTINGS: tuple[str, ...]

    def outputs(self) -> dict[str, str]:
        """Output names and their units."""
        ...

    def sensitivity_paths(self, device: Device) -> list[str]:
        """The parameters sensitivities can be taken to (device paths, drive settings)."""
        ...

    def drive_paths(self) -> list[str]:
        """The drive settings a point sets (of drive.frequency, drive.dc, drive.ac): an
        analysis without a drive takes none."""
        ...

    def designed_paths(self) -> list[str]:
        """The parameters and drive settings the analysis chooses itself at every point
        (an optimum's design variables): a point cannot set them."""
        ...

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        """The outputs at a device and drive settings (drive.frequency, drive.dc,
        drive.ac), their sensitivities to the paths `wanted`, from a neighbour's solution
        `warm` (None: cold)."""
        ...


@dataclass
class PointRecord:
    """One evaluated point: where it is, what was found, how it was started, how long it
    took."""

    index: int
    coords: dict[str, Any]
    outcome: PointOutcome
    start: str            # 'neighbour', 'cold', or 'cold after neighbour failed'
    seconds: float


DevicePoint = Callable[[dict[str, Any]], "tuple[Device, dict[str, float]]"]
"""The device and drive settings at a point's coordinates."""


def evaluate_point(analysis: PointAnalysis, device_at: DevicePoint, coords: dict[str, Any],
                   warm: Any, wanted: Sequence[str], index: int) -> PointRecord:
    """One point: from the neighbour's solution if there is one, cold otherwise or if
    that fails. A point whose device cannot be built (e.g. fails the schema) is a failed
    point with the reason."""
    clock = time.perf_counter()
    try:
        device, drive = device_at(coords)
    except ValueError as err:
        outcome = PointOutcome(False, f"invalid design: {err}", {})
        return PointRecord(index, coords, outcome, "none", time.perf_counter() - clock)
    start = "cold" if warm is None else "neighbour"
    outcome = _guarded(analysis, device, drive, warm, wanted)
    if not outcome.ok and warm is not None:
        outcome = _guarded(analysis, device, drive, None, wanted)
        start = "cold after neighbour failed"
    return PointRecord(index, coords, outcome, start, time.perf_counter() - clock)


def _guarded(analysis: PointAnalysis, device: Device, drive: Mapping[str, float], warm: Any,
             wanted: Sequence[str]) -> PointOutcome:
    """The analysis at a point; an error it raises is that point's failure (with the
    error), not the study's."""
    try:
        return analysis.evaluate(device, drive, warm, wanted)
    except (interrupts.Interrupted, KeyboardInterrupt, MemoryError):
        raise
    except Exception as err:  # noqa: BLE001 - any error of one point is that point's
        return PointOutcome(False, f"error: {type(err).__name__}: {err}", {})


def spaced(start: float, stop: float, num: int, spacing: str) -> tuple[float, ...]:
    """num values from start to stop inclusive, linear or log spaced."""
    if spacing == "log":
        return tuple(float(v) for v in np.geomspace(start, stop, num))
    return tuple(float(v) for v in np.linspace(start, stop, num))


def gradient_table(gradient: np.ndarray, names: Sequence[str], wanted: Sequence[str],
                   factor: float = 1.0) -> dict[str, float | None]:
    """The entries of a gradient over `names` that are `wanted`, times `factor` (the
    output's unit per SI unit)."""
    return {path: float(gradient[names.index(path)] * factor) for path in wanted}


def finite_or_none(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)
