"""Running a committed study with changed settings, for tests."""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from typer.testing import CliRunner

from flapopt.cli import app

from .conftest import ROOT

runner = CliRunner()


def run_study(tmp_path: Path, study: str, device: Path, **settings):
    """Run configs/studies/<study>.yaml on `device` with `settings` replaced, into a
    folder of tmp_path; the CLI result and the summary (None if none was written)."""
    data = yaml.safe_load((ROOT / "configs" / "studies" / f"{study}.yaml").read_text())
    data["device"] = str(device)
    data["settings"].update(settings)
    path = tmp_path / f"{study}.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / study
    result = runner.invoke(app, ["run", str(path), "--out", str(out)])
    summary = out / "summary.json"
    return result, json.loads(summary.read_text()) if summary.exists() else None
