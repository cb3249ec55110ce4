"""Writing results: everything is staged in a temporary folder next to the destination
and moved into place only when complete, with the resolved config, its hash and the
versions that produced it."""

from __future__ import annotations

import csv
import hashlib
import json
import os
import platform
import shutil
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import casadi
import numpy as np

import flapopt


class SolverError(RuntimeError):
    """A study whose solver could not produce its result; the message gives the status.
    Nothing is written."""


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


class ResultWriter:
    """Collects the files of one result folder and publishes them atomically.

    Use as a context manager: on success the staged folder replaces `destination`; on an
    exception nothing under `destination` changes."""

    def __init__(self, destination: Path, resolved_config: dict[str, Any]):
        self.destination = Path(destination)
        self.resolved_config = resolved_config
        self._stage: Path | None = None

    def __enter__(self) -> ResultWriter:
        self.destination.parent.mkdir(parents=True, exist_ok=True)
        self._stage = Path(tempfile.mkdtemp(prefix=f".{self.destination.name}.",
                                            dir=self.destination.parent))
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        assert self._stage is not None
        if exc_type is not None:
            shutil.rmtree(self._stage, ignore_errors=True)
            return
        self.write_text("config.resolved.json", to_json({
            "config": self.resolved_config, "provenance": provenance(self.resolved_config)}))
        old = None
        if self.destination.exists():
            old = self.destination.with_name(f".{self.destination.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(self.destination, old)
        os.replace(self._stage, self.destination)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)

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

    def save_figure(self, name: str, figure) -> None:
        figure.savefig(self.path(name), dpi=130, bbox_inches="tight")


def _csv_cell(value: Any) -> Any:
    if isinstance(value, float | np.floating):
        return f"{float(value):.10g}"
    return value
