import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from flapopt.cli import app

from .conftest import ROOT

runner = CliRunner()
STUDY = ROOT / "configs" / "studies" / "lf1203_freqresp.yaml"


def _study(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load(STUDY.read_text())
    data["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    edit(data)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("edit, field", [
    (lambda d: d.update(problem="levitate"), "problem"),
    (lambda d: d.update(device="nowhere.yaml"), "device"),
    (lambda d: d["settings"]["frequency"].update(start="300 Hz"), "settings.frequency"),
    (lambda d: d["settings"]["frequency"].update(stop="200 V"), "settings.frequency.stop"),
    (lambda d: d["settings"].update(speed="fast"), "settings.speed"),
])
def test_bad_study_exits_2_and_names_field(tmp_path, edit, field):
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(_study(tmp_path, edit)), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert field in result.output
    assert not out.exists()


def test_freqresp_study_writes_summary_data_and_figures(tmp_path):
    out = tmp_path / "fr"
    result = runner.invoke(app, ["run", str(STUDY), "--out", str(out)])
    assert result.exit_code == 0, result.output
    names = {p.name for p in out.iterdir()}
    assert {"summary.json", "freqresp.csv", "bode_phi.png", "bode_psi.png",
            "config.resolved.json"} <= names
    summary = json.loads((out / "summary.json").read_text())
    for env in ("air", "vacuum"):
        modes = summary[env]["modes_hz"]
        assert modes == sorted(modes) and len(modes) == 2
        assert abs(summary[env]["resonance_hz"] - modes[0]) < 1.0
    assert summary["air"]["resonance_hz"] < summary["vacuum"]["resonance_hz"]
