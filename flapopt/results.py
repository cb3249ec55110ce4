"""Writing results: everything is staged in the destination's staging folder and moved
into place only when complete, with the resolved config, its hash, the versions that
produced it and the manifest that marks the folder as flapopt's (`flapopt.publish`)."""

from __future__ import annotations

import csv
import hashlib
import json
import platform
import shutil
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

import casadi
import filelock
import numpy as np

import flapopt
from flapopt import interrupts, publish
from flapopt.outputs import heading_of


class SolverError(RuntimeError):
    """A study whose solver could not produce its result; the message gives the status.
    The result folder is left untouched; `diagnostics` is the folder of the failure's
    diagnostics once written, `details` what they should say."""

    def __init__(self, message: str, details: dict[str, Any] | None = None,
                 diagnostics: Path | None = None) -> None:
        super().__init__(message)
        self.details = details or {}
        self.diagnostics = diagnostics


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return None if not np.isfinite(value) else float(value)
    return value


def to_json(value: Any) -> str:
    """JSON text of nested dicts/lists of numbers, NumPy values and strings (NaN -> null)."""
    return json.dumps(_plain(value), indent=2, sort_keys=False) + "\n"


def config_hash(resolved: dict[str, Any]) -> str:
    """SHA-256 of the resolved config, canonical JSON."""
    return hashlib.sha256(json.dumps(_plain(resolved), sort_keys=True).encode()).hexdigest()


def provenance(resolved: dict[str, Any]) -> dict[str, str]:
    return {
        "flapopt": flapopt.__version__,
        "casadi": casadi.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "config_sha256": config_hash(resolved),
    }


@dataclass
class Result:
    """What a problem kind produces: its summary, its tables (CSV files: header and rows),
    texts (e.g. a device file), datasets (NetCDF files) and figures (PNG files), by file
    name, and `failure` when
    the run could not produce the result it was asked for (then everything is published
    as diagnostics into `<destination>.failed/` and the run exits 1). Written by
    `write_result` only."""

    summary: dict[str, Any]
    tables: dict[str, tuple[Sequence[str], Iterable[Sequence[Any]]]] = field(
        default_factory=dict)
    figures: dict[str, Any] = field(default_factory=dict)
    texts: dict[str, str] = field(default_factory=dict)
    datasets: dict[str, Any] = field(default_factory=dict)
    failure: str | None = None

    def table(self, name: str, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
        """A CSV table; its header's column keys become headings `name [unit]`
        (`flapopt.outputs.heading_of`: `mean_lift_uN` -> `mean_lift [uN]`)."""
        self.tables[name] = ([heading_of(key) for key in header], rows)

    def figure(self, name: str, figure: Any) -> None:
        self.figures[name] = figure

    def text(self, name: str, content: str) -> None:
        self.texts[name] = content

    def dataset(self, name: str, dataset: Any) -> None:
        """An xarray Dataset, written as NetCDF (e.g. a sweep's grid of outputs)."""
        self.datasets[name] = dataset

    def failed(self, message: str) -> Result:
        """Mark the result as a failure with its reason; returns itself."""
        self.failure = message
        return self


def write_result(destination: Path | publish.Destination, resolved_config: dict[str, Any],
                 result: Result) -> Path:
    """Publish a Result (summary.json, CSV, PNG, the resolved config, the manifest) into
    its destination, or into `<destination>.failed/` with SolverError if it failed."""
    with ResultWriter(destination, resolved_config) as out:
        out.write_summary(result.summary)
        for name, (header, rows) in result.tables.items():
            out.write_csv(name, header, rows)
        for name, content in result.texts.items():
            out.write_text(name, content)
        for name, dataset in result.datasets.items():
            out.write_netcdf(name, dataset)
        for name, figure in result.figures.items():
            out.save_figure(name, figure)
        if result.failure is not None:
            out.fail(result.failure)
        return out.destination


class ResultWriter:
    """Collects the files of one result folder and publishes them atomically (see
    `flapopt.publish` for the rules).

    Use as a context manager: on success the staged folder replaces `destination`; on an
    exception nothing under `destination` changes. `fail` publishes what was written as
    diagnostics into `<destination>.failed/` instead and raises SolverError."""

    def __init__(self, destination: Path | publish.Destination,
                 resolved_config: dict[str, Any]):
        self.target = destination if isinstance(destination, publish.Destination) \
            else publish.destination(destination)
        self.destination = self.target.path
        self.resolved_config = resolved_config
        self._stage: Path | None = None
        self._lock: filelock.BaseFileLock | None = None

    def __enter__(self) -> ResultWriter:
        self._lock = self.target.lock()
        try:
            publish.recover(self.target)
            self._stage = publish.new_staging(self.target)
        except BaseException:
            self._lock.release()
            raise
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        assert self._lock is not None
        try:
            if exc_type is None and self._stage is not None:
                interrupts.check()
                self._seal("complete")
                self.target.check()   # the folder may have changed during the run
                publish.swap_in(self._stage, self.destination, self.target.retired)
                self._stage = None
        finally:
            if self._stage is not None:
                shutil.rmtree(self._stage, ignore_errors=True)
            self._lock.release()

    def _seal(self, status: str) -> None:
        assert self._stage is not None
        self.write_text("config.resolved.json", to_json({
            "config": self.resolved_config, "provenance": provenance(self.resolved_config)}))
        publish.seal(self._stage, {"status": status,
                                   "study": self.resolved_config.get("study"),
                                   **provenance(self.resolved_config)})

    def publish_failure(self) -> Path:
        """Publish what was written as the diagnostics of a failed run into
        `<destination>.failed/` (the result itself is left untouched); its path."""
        interrupts.check()
        self._seal("failed")
        self.target.check()
        failed = self.target.failed
        assert self._stage is not None
        publish.swap_in(self._stage, failed, failed.with_name(f".{failed.name}.old"))
        self._stage = None
        return failed

    def fail(self, message: str) -> NoReturn:
        """`publish_failure`, then raise SolverError(message) naming the folder."""
        failed = self.publish_failure()
        raise SolverError(f"{message}; diagnostics in {failed}", diagnostics=failed)

    def path(self, name: str) -> Path:
        assert self._stage is not None, "use ResultWriter as a context manager"
        return self._stage / name

    def write_text(self, name: str, text: str) -> None:
        self.path(name).write_text(text)

    def write_json(self, name: str, value: Any) -> None:
        self.write_text(name, to_json(value))

    def write_summary(self, summary: dict[str, Any]) -> None:
        """summary.json with the provenance attached."""
        self.write_json("summary.json", {**summary,
                                         "provenance": provenance(self.resolved_config)})

    def write_csv(self, name: str, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
        with self.path(name).open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for row in rows:
                writer.writerow([_csv_cell(v) for v in row])

    def write_netcdf(self, name: str, dataset: Any) -> None:
        dataset.to_netcdf(self.path(name))

    def save_figure(self, name: str, figure) -> None:
        figure.savefig(self.path(name), dpi=130, bbox_inches="tight")


def _csv_cell(value: Any) -> Any:
    if isinstance(value, float | np.floating):
        return f"{float(value):.10g}"
    return value


def write_failure(destination: publish.Destination, resolved_config: dict[str, Any],
                  error: SolverError) -> Path:
    """The diagnostics folder of a failed run: the one it wrote, or one with
    `failure.json` (message and details) and the resolved config."""
    if error.diagnostics is not None:
        return error.diagnostics
    with ResultWriter(destination, resolved_config) as out:
        out.write_json("failure.json", {"error": str(error), **error.details})
        return out.publish_failure()
