"""Executors of a plan (`flapopt.optimize.sweep.Plan`): the same chunks of neighbouring
points, in this process (`SerialExecutor`) or on Dask workers (`DaskExecutor`: a
`distributed.LocalCluster` of worker processes started and stopped here, or an existing
cluster at a scheduler address).

What travels to a worker is a `ChunkJob`: the `PointContext` (the study — its validated
config, no CasADi object — and the name of the function that builds the point analysis
from it), the chunk's points and the solution that starts its first point. Each worker
process builds the analysis once per context (`PointContext.build`, a per-process cache:
models, collocation and NLP functions are built once per worker and reused by every task)
and walks its chunk, each point warm-started from the one before. Chunks do not depend on
each other except on the plan's seeds (e.g. the nominal design every sample starts from),
which run first; so the result does not depend on the executor or the number of workers.

`execute` drives an executor with a checkpoint store (`flapopt.checkpoints`): the points
it holds are not recomputed (a chunk resumes at its first missing point, from the stored
solution before it), and every point that finishes is written to it at once."""

from __future__ import annotations

import importlib
import logging
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from flapopt.console import progress
from flapopt.optimize.sweep import Plan, PointOutcome, PointRecord, evaluate_point

_CONTEXTS: dict[str, tuple] = {}


@dataclass(frozen=True)
class PointContext:
    """How to build what evaluates a study's points or tasks, by name, anywhere:
    `module.function(study)` (for a plan: (analysis, device_at, wanted sensitivities)).
    `key` (the study's hash) names it in each process's cache."""

    module: str
    function: str
    study: Any
    key: str

    def primed(self, built: Any) -> PointContext:
        """This context with what it builds already built in this process."""
        _CONTEXTS[self.key] = built
        return self

    def build(self) -> Any:
        if self.key not in _CONTEXTS:
            builder = getattr(importlib.import_module(self.module), self.function)
            _CONTEXTS[self.key] = builder(self.study)
        return _CONTEXTS[self.key]


@dataclass
class ChunkJob:
    """One task: consecutive points of a chunk and the solution that starts the first."""

    context: PointContext
    indices: list[int]
    coords: list[dict[str, Any]]
    warm: Any = None


def run_chunk(job: ChunkJob) -> list[tuple[PointRecord, Any]]:
    """Evaluate a chunk's points in order, each from the last good solution before it;
    (record without its solution, solution) per point."""
    try:
        analysis, device_at, wanted = job.context.build()
    except Exception as err:  # noqa: BLE001 - a worker that cannot build fails its points
        outcome = PointOutcome(False, f"error: the analysis could not be built: {err}", {})
        return [(PointRecord(k, c, outcome, "none", 0.0), None)
                for k, c in zip(job.indices, job.coords, strict=True)]
    warm = job.warm
    results = []
    for k, coords in zip(job.indices, job.coords, strict=True):
        record = evaluate_point(analysis, device_at, coords, warm, wanted, k)
        solution, record.outcome.warm = record.outcome.warm, None
        results.append((record, solution if record.outcome.ok else None))
        if record.outcome.ok:
            warm = solution
    return results


def warm_for(plan: Plan, index: int, solutions: dict[int, Any]) -> Any:
    """The solution that starts point `index`: that of its warm source, or, if that one
    failed or is missing, of the source's own source, and so on (None: cold)."""
    source = plan.warm_from[index]
    while source is not None and source not in solutions:
        source = plan.warm_from[source]
    return None if source is None else solutions[source]


def jobs(plan: Plan, context: PointContext, chunks: Iterable[range], done: set[int],
         solutions: dict[int, Any]) -> list[ChunkJob]:
    """The jobs of the chunks' points that are not done (a partly done chunk resumes at
    its first missing point)."""
    out = []
    for chunk in chunks:
        remaining = [k for k in chunk if k not in done]
        if remaining:
            out.append(ChunkJob(context, remaining, [plan.points[k] for k in remaining],
                                warm_for(plan, remaining[0], solutions)))
    return out


class SerialExecutor:
    """The chunks one after another in this process."""

    kind = "serial"
    workers = 1

    def map(self, function: Callable, context: PointContext, items: list,
            on_result: Callable[[Any], None] | None = None) -> list:
        """function(context, item) for every item, in order (independent tasks, e.g. the
        starts of a multistart)."""
        results = []
        for item in items:
            results.append(function(context, item))
            if on_result:
                on_result(results[-1])
        return results

    def run(self, plan: Plan, context: PointContext, done: set[int],
            solutions: dict[int, Any]) -> Iterator[tuple[PointRecord, Any]]:
        from flapopt import interrupts

        for wave in _waves(plan):
            for job in jobs(plan, context, wave, done, solutions):
                for record, solution in run_chunk(job):
                    interrupts.check()
                    if solution is not None:
                        solutions[record.index] = solution
                    yield record, solution


class DaskExecutor:
    """The chunks as tasks on Dask workers: a LocalCluster of `workers` processes (one
    thread each, started and stopped here), or the cluster at `scheduler`."""

    kind = "dask"

    def __init__(self, workers: int = 2, scheduler: str | None = None):
        self.workers = workers
        self.scheduler = scheduler
        self.startup_s = 0.0

    def _connect(self):
        """(client, cluster or None): a local cluster started here, or the scheduler's."""
        import dask
        from distributed import Client, LocalCluster

        clock = time.perf_counter()
        cluster = None
        if self.scheduler is None:
            # the workers' statistical profiler samples every task's stack 100 times a
            # second under the GIL: off, it costs the solvers nothing
            dask.config.set({"distributed.worker.profile.enabled": False})
            cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                   processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR)
            client = Client(cluster)
        else:
            client = Client(self.scheduler)
            self.workers = len(client.scheduler_info().get("workers", {})) or self.workers
        self.startup_s = time.perf_counter() - clock
        return client, cluster

    def map(self, function: Callable, context: PointContext, items: list,
            on_result: Callable[[Any], None] | None = None) -> list:
        """function(context, item) for every item on the workers, results in order."""
        from distributed import as_completed

        client, cluster = self._connect()
        try:
            futures = [client.submit(function, context, item, pure=False) for item in items]
            for future in as_completed(futures):
                future.result()
                if on_result:
                    on_result(None)
            return client.gather(futures)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()

    def run(self, plan: Plan, context: PointContext, done: set[int],
            solutions: dict[int, Any]) -> Iterator[tuple[PointRecord, Any]]:
        from distributed import as_completed

        client, cluster = self._connect()
        try:
            for wave in _waves(plan):
                futures = {client.submit(run_chunk, job, pure=False): job
                           for job in jobs(plan, context, wave, done, solutions)}
                for future in as_completed(futures):
                    try:
                        results = future.result()
                    except Exception as err:  # noqa: BLE001 - a lost task fails its points
                        job = futures[future]
                        outcome = PointOutcome(False, f"error: the task failed: {err}", {})
                        results = [(PointRecord(k, c, outcome, "none", 0.0), None)
                                   for k, c in zip(job.indices, job.coords, strict=True)]
                    for record, solution in results:
                        if solution is not None:
                            solutions[record.index] = solution
                        yield record, solution
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


def _waves(plan: Plan) -> list[list[range]]:
    """The seed chunks, then the others."""
    seeds = [plan.chunks[i] for i in plan.seeds]
    rest = [c for i, c in enumerate(plan.chunks) if i not in plan.seeds]
    return [w for w in (seeds, rest) if w]


def execute(plan: Plan, context: PointContext, executor, checkpoint=None,
            retry_failed: bool = False, desc: str = "points",
            on_record: Callable[[PointRecord], None] | None = None
            ) -> tuple[list[PointRecord], int]:
    """Run a plan on an executor with a progress bar (points done of the total, failures,
    time left) and, if given, a checkpoint store; the records in plan order and how many
    came from the checkpoint."""
    done = checkpoint.done(retry_failed) if checkpoint is not None else {}
    records = {k: record for k, (record, _) in done.items()}
    solutions = {k: warm for k, (record, warm) in done.items()
                 if record.outcome.ok and warm is not None}
    resumed = len(records)
    with progress(len(plan), desc) as bar:
        bar.update(resumed)
        for record, solution in executor.run(plan, context, set(records), solutions):
            if checkpoint is not None:
                checkpoint.add(record, solution)
            records[record.index] = record
            bar.update(1)
            bar.set_postfix(failed=sum(not r.outcome.ok for r in records.values()))
            if on_record:
                on_record(record)
    return [records[k] for k in sorted(records)], resumed
