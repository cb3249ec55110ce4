"""What flapopt writes and replaces: only its own folders, atomically, under a lock; a
failed or interrupted run leaves the previous result untouched; results say when they
are incomplete."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import yaml
from typer.testing import CliRunner

from flapopt.cli import app
from flapopt.publish import MANIFEST, Destination, new_staging

from .conftest import DEVICES

runner = CliRunner()
LF1203 = DEVICES / "lf1203.yaml"
STATIC = ["static", str(LF1203), "--voltage", "0:20:10"]


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _periodic_study(tmp_path: Path, name: str, **settings) -> Path:
    study = {"name": name, "device": str(LF1203), "problem": "periodic",
             "settings": {"environment": "air", "kinematics": "linearised",
                          "drives": [{"dc": "75 V", "ac": "25 V"}],
                          "frequency": {"start": "30 Hz", "stop": "45 Hz", "points": 61},
                          "mesh": {"intervals": 20, "degree": 4}, **settings}}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(study))
    return path


def test_a_flapopt_folder_is_replaced_and_marked(tmp_path):
    out = tmp_path / "static"
    for _ in range(2):
        result = runner.invoke(app, [*STATIC, "--out", str(out)])
        assert result.exit_code == 0, result.output
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["written_by"] == "flapopt" and manifest["status"] == "complete"
    assert set(manifest["files"]) == {p.name for p in out.iterdir()} - {MANIFEST}
    assert stat.S_IMODE(out.stat().st_mode) == 0o755
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o644 for p in out.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) == [".static.lock", "static"]


def test_a_file_added_to_a_result_folder_is_never_deleted(tmp_path):
    out = tmp_path / "static"
    assert runner.invoke(app, [*STATIC, "--out", str(out)]).exit_code == 0
    (out / "my_notes.txt").write_text("keep me")
    result = runner.invoke(app, [*STATIC, "--out", str(out)])
    assert result.exit_code == 2
    assert "my_notes.txt" in result.output
    assert (out / "my_notes.txt").read_text() == "keep me"


def test_a_stale_staging_folder_is_discarded_with_a_message(tmp_path):
    out = tmp_path / "static"
    target = Destination(out)
    target.path.parent.mkdir(exist_ok=True)
    new_staging(target)                      # as left by a run killed while writing
    (target.staging / "summary.json").write_text("{half")
    result = runner.invoke(app, [*STATIC, "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "discarding the unfinished output" in result.output
    assert not target.staging.exists()
    json.loads((out / "summary.json").read_text())


def test_concurrent_runs_into_one_destination_all_finish_complete(tmp_path):
    out = tmp_path / "static"
    runs = [subprocess.Popen([sys.executable, "-m", "flapopt.cli", *STATIC, "--out",
                              str(out)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True) for _ in range(3)]
    outputs = [run.communicate(timeout=300)[0] for run in runs]
    assert [run.returncode for run in runs] == [0, 0, 0], outputs
    manifest = json.loads((out / MANIFEST).read_text())
    assert sorted(manifest["files"]) == sorted(p.name for p in out.iterdir()
                                               if p.name != MANIFEST)
    json.loads((out / "summary.json").read_text())
    leftovers = [p.name for p in tmp_path.iterdir() if p.name not in ("static",
                                                                      ".static.lock")]
    assert leftovers == []


#: runs the CLI with every design NLP given an IPOPT iteration callback that sends the
#: process SIGINT at the third iteration: a Ctrl-C that lands inside IPOPT, every time
SIGINT_IN_IPOPT = """
import os, signal, sys
import casadi as ca

class SigintAtThirdIteration(ca.Callback):
    def __init__(self, nx, ng, npar):
        ca.Callback.__init__(self)
        self.sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "lam_p": npar, "f": 1}
        self.calls = 0
        self.construct("sigint", {})
    def get_n_in(self): return ca.nlpsol_n_out()
    def get_n_out(self): return 1
    def get_name_in(self, i): return ca.nlpsol_out(i)
    def get_name_out(self, i): return "ret"
    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.sizes.get(ca.nlpsol_out(i), 0), 1)
    def eval(self, arg):
        self.calls += 1
        if self.calls == 3:
            print("sending SIGINT inside IPOPT", flush=True)
            os.kill(os.getpid(), signal.SIGINT)
        return [0]

callbacks, nlpsol = [], ca.nlpsol
def patched(name, plugin, nlp, opts=None):
    opts = dict(opts or {})
    if name == "design":
        callbacks.append(SigintAtThirdIteration(nlp["x"].numel(), nlp["g"].numel(),
                                                nlp["p"].numel()))
        opts["iteration_callback"] = callbacks[-1]
    return nlpsol(name, plugin, nlp, opts)
ca.nlpsol = patched

from flapopt.cli import app
sys.exit(app(sys.argv[1:]))
"""


def test_sigint_inside_ipopt_exits_130_and_keeps_the_old_result(tmp_path):
    out = tmp_path / "result"
    assert runner.invoke(app, [*STATIC, "--out", str(out)]).exit_code == 0
    old = _files(out)
    study = yaml.safe_load((Path(__file__).parents[1] / "configs" / "studies"
                            / "max_lift_per_weight.yaml").read_text())
    study["device"] = str(DEVICES / "lf1203_redesign.yaml")
    study["settings"].update(multistart={"starts": 0},
                             start={"start": "100 Hz", "stop": "140 Hz", "points": 9})
    path = tmp_path / "opt.yaml"
    path.write_text(yaml.safe_dump(study))
    run = subprocess.run([sys.executable, "-c", SIGINT_IN_IPOPT, "run", str(path), "--out",
                          str(out)], capture_output=True, text=True, timeout=300)
    output = run.stdout + run.stderr
    assert "sending SIGINT inside IPOPT" in output
    assert run.returncode == 130, output
    assert "IPOPT:" not in output, "the run must stop, not carry on after the solve"
    assert "interrupted (SIGINT)" in output
    assert _files(out) == old
    assert not (tmp_path / "result.failed").exists()


def test_a_truncated_sweep_says_it_is_incomplete(tmp_path):
    path = _periodic_study(tmp_path, "truncated", max_points=6)
    out = tmp_path / "truncated"
    result = runner.invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False
    assert (summary["air_model"], summary["aerodynamic_forces"],
            summary["viscous_damping"]) == ("quasi_steady", "quasi-steady", "vacuum")
    branch = summary["branches"][0]
    assert branch["complete"] is False and branch["orbits"] == 6
    assert branch["reached_hz"] < 45.0
    assert "max_points" in branch["stop_reason"]
    assert "INCOMPLETE" in result.output and "stopped before 45 Hz" in result.output


def test_a_sweep_where_every_point_fails_exits_1_and_keeps_the_old_result(tmp_path):
    out = tmp_path / "coarse"
    assert runner.invoke(app, [*STATIC, "--out", str(out)]).exit_code == 0
    old = _files(out)
    # one interval of degree 2 cannot represent the orbit: Newton converges on the
    # discrete equations, but the re-integrated orbit does not close
    path = _periodic_study(tmp_path, "coarse", mesh={"intervals": 1, "degree": 2},
                           frequency={"start": "30 Hz", "stop": "31 Hz", "points": 3},
                           continuation="natural")
    result = runner.invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 1, result.output
    assert "coarse.failed" in result.output
    assert _files(out) == old
    diagnostics = json.loads((tmp_path / "coarse.failed" / "summary.json").read_text())
    assert diagnostics["converged_points"] == 0
    assert all(not pt["converged"] and not pt["verified"] for pt in diagnostics["points"])
    closed = [pt for pt in diagnostics["points"] if pt["closure_error"] is not None]
    assert closed and all("closure error" in pt["solver_status"] for pt in closed)
    manifest = json.loads((tmp_path / "coarse.failed" / MANIFEST).read_text())
    assert manifest["status"] == "failed"


def test_failure_folder_is_replaced_on_the_next_failure(tmp_path):
    path = _periodic_study(tmp_path, "coarse", mesh={"intervals": 1, "degree": 2},
                           frequency={"start": "30 Hz", "stop": "31 Hz", "points": 3},
                           continuation="natural")
    for _ in range(2):
        result = runner.invoke(app, ["run", str(path), "--out", str(tmp_path / "coarse")])
        assert result.exit_code == 1, result.output
    assert not (tmp_path / "coarse").exists()
    assert os.path.isdir(tmp_path / "coarse.failed")
