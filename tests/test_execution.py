"""Executors, checkpoints and resume: serial and a 2-worker Dask LocalCluster give the
same points; an error at one point fails that point only; a run killed with SIGKILL and
resumed equals an uninterrupted run and recomputes no finished point; a resume after the
study changed is refused."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from flapopt.optimize.executors import DaskExecutor, PointContext, SerialExecutor, execute
from flapopt.optimize.sweep import Axis, grid_plan

ROOT = Path(__file__).resolve().parents[1]
ORBIT = {"environment": "air", "kinematics": "linearised",
         "drives": [{"dc": "75 V", "ac": "75 V"}], "frequency": "37 Hz",
         "mesh": {"intervals": 40, "degree": 4}}


def sweep_file(folder: Path, name: str, values: list[str], extra: dict | None = None) -> Path:
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump({
        "name": name, "device": str(ROOT / "configs" / "devices" / "lf1203.yaml"),
        "problem": "sweep", "settings": {
            "over": [{"path": "drive.ac", "values": ["60 V", "75 V"]},
                     {"path": "wing.pitch_hinge.thickness", "values": values}],
            "analysis": {"problem": "periodic", "settings": ORBIT},
            "outputs": ["mean_lift_uN", "phi_pp_deg"],
            "sensitivities": ["wing.pitch_hinge.thickness"], **(extra or {})}}))
    return path


def flapopt(*args: str, **options) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "flapopt.cli", *args], capture_output=True,
                          text=True, cwd=ROOT, **options)


def points(summary: dict) -> list[tuple]:
    return [(tuple(sorted(p["coords"].items())), p["ok"], p["outputs"], p["sensitivities"])
            for p in summary["points"]]


def test_serial_and_dask_give_the_same_sweep(tmp_path):
    path = sweep_file(tmp_path, "same", ["24 um", "25.74 um", "27 um"])
    serial = flapopt("run", str(path), "--out", str(tmp_path / "serial"))
    assert serial.returncode == 0, serial.stderr
    dask = flapopt("run", str(path), "--out", str(tmp_path / "dask"), "--workers", "2")
    assert dask.returncode == 0, dask.stderr
    a, b = (json.loads((tmp_path / d / "summary.json").read_text())
            for d in ("serial", "dask"))
    assert points(a) == points(b)
    assert a["executor"]["kind"] == "serial" and b["executor"]["kind"] == "dask"
    assert b["executor"]["workers"] == 2 and b["executor"]["chunks"] == 2
    assert not (tmp_path / ".dask.checkpoint").exists()    # dropped once published


@pytest.mark.parametrize("executor", [SerialExecutor(), DaskExecutor(2)],
                         ids=["serial", "dask"])
def test_an_error_at_one_point_fails_that_point_only(executor):
    plan = grid_plan([Axis("drive.ac", (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), "V")], chunk_size=3)
    context = PointContext("tests.raising_point", "context", None, "raising")
    records, resumed = execute(plan, context, executor)
    assert resumed == 0 and len(records) == 6
    failed = [r for r in records if not r.outcome.ok]
    assert [r.coords["drive.ac"] for r in failed] == [3.0]
    assert "this point always fails" in failed[0].outcome.status
    assert [r.outcome.outputs["square"] for r in records if r.outcome.ok] == [1, 4, 16, 25, 36]
    # within a chunk each point starts from the one before; a chunk starts cold
    # (the failing point was retried cold)
    assert [r.start for r in records] == ["cold", "neighbour", "cold after neighbour failed",
                                          "cold", "neighbour", "neighbour"]


def test_killed_run_resumes_without_recomputing(tmp_path):
    values = [f"{t} um" for t in (23, 24, 25, 26, 27, 28, 29, 30)]
    path = sweep_file(tmp_path, "killed", values,
                      {"analysis": {"problem": "periodic", "settings": {
                          **ORBIT, "mesh": {"intervals": 120, "degree": 4}}}})
    out = tmp_path / "killed"
    store = tmp_path / ".killed.checkpoint"
    process = subprocess.Popen([sys.executable, "-m", "flapopt.cli", "run", str(path),
                                "--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    done = 0
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None:
        if store.exists():
            try:
                with sqlite3.connect(store, timeout=1) as connection:
                    done = connection.execute("SELECT COUNT(*) FROM points").fetchone()[0]
            except sqlite3.Error:
                done = 0
            if done >= 4:
                break
        time.sleep(0.02)
    assert process.poll() is None, "the run ended before it could be killed"
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert not out.exists() and store.exists()
    with sqlite3.connect(store) as connection:
        finished = connection.execute("SELECT COUNT(*) FROM points").fetchone()[0]
    assert 4 <= finished < 16

    changed = sweep_file(tmp_path, "killed", values[:-1],
                         {"analysis": {"problem": "periodic", "settings": {
                             **ORBIT, "mesh": {"intervals": 120, "degree": 4}}}})
    refused = flapopt("run", str(changed), "--out", str(out), "--resume")
    assert refused.returncode == 2 and "--resume" in refused.stderr, refused.stderr
    assert store.exists() and not out.exists()

    path = sweep_file(tmp_path, "killed", values,
                      {"analysis": {"problem": "periodic", "settings": {
                          **ORBIT, "mesh": {"intervals": 120, "degree": 4}}}})
    resumed = flapopt("run", str(path), "--out", str(out), "--resume")
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["executor"]["resumed_points"] == finished
    assert summary["executor"]["computed_points"] == 16 - finished
    assert not store.exists()
    whole = flapopt("run", str(path), "--out", str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr
    assert points(summary) == points(json.loads((tmp_path / "whole" / "summary.json")
                                                .read_text()))


def test_serial_and_dask_give_the_same_multistart(tmp_path):
    data = yaml.safe_load((ROOT / "configs" / "studies" / "max_lift_per_weight_suex.yaml")
                          .read_text())
    data["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    data["settings"].update(mesh={"intervals": 24, "degree": 4},
                            start={"start": "20 Hz", "stop": "120 Hz", "points": 21},
                            multistart={"starts": 3, "seed": 5})
    path = tmp_path / "multistart.yaml"
    path.write_text(yaml.safe_dump(data))
    serial = flapopt("run", str(path), "--out", str(tmp_path / "serial"))
    dask = flapopt("run", str(path), "--out", str(tmp_path / "dask"), "--workers", "2")
    assert serial.returncode == 0 and dask.returncode == 0, serial.stderr + dask.stderr
    a, b = (json.loads((tmp_path / d / "summary.json").read_text())["multistart"]
            for d in ("serial", "dask"))
    assert a["executor"]["kind"] == "serial" and b["executor"]["kind"] == "dask"
    assert [r["start"] for r in a["runs"]] == [r["start"] for r in b["runs"]]
    assert [r["objective"] for r in a["runs"]] == pytest.approx(
        [r["objective"] for r in b["runs"]], rel=1e-9)


def test_serial_and_dask_give_the_same_periodic_branches(tmp_path):
    """The drives of a periodic study are branches run on the executor, one per drive."""
    path = tmp_path / "branches.yaml"
    path.write_text(yaml.safe_dump({
        "name": "branches", "device": str(ROOT / "configs" / "devices" / "lf1203.yaml"),
        "problem": "periodic", "settings": {
            **ORBIT, "drives": [{"dc": "75 V", "ac": "25 V"}, {"dc": "75 V", "ac": "75 V"}],
            "frequency": {"start": "34 Hz", "stop": "38 Hz", "points": 9},
            "trace_frequency": "36 Hz"}}))
    runs = [flapopt("run", str(path), "--out", str(tmp_path / d), *extra)
            for d, extra in (("serial", ()), ("dask", ("--workers", "2")))]
    assert all(r.returncode == 0 for r in runs), [r.stderr for r in runs]
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("serial", "dask"))
    keys = ("frequency_hz", "phi_pp_deg", "mean_lift_uN", "converged")
    assert [[p[k] for k in keys] for p in a["points"]] == [[p[k] for k in keys]
                                                           for p in b["points"]]
    assert a["traces"] == b["traces"] and a["branches"] == b["branches"]
