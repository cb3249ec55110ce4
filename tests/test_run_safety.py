"""Run safety (issue 25, classes 2, 3 and 5): executors, checkpoints, destinations and
the environment, as an adversarial user would try them.

Every refusal is the contract of `tests/refusals.py` (exit 2, one `error:` line naming
the field, no traceback, nothing written, nothing deleted); the runs that must go on
(a damaged store without --resume, a damaged pint cache, `extends` through links) say
what they did. Signals, concurrent runs and Dask clusters are real subprocesses; after
each, no process of its session is left."""

from __future__ import annotations

import base64
import json
import os
import pickle
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import psutil
import pytest
import yaml
from flapopt.problems import KINDS
from flapopt.problems.execution import plan_key
from flapopt.problems.sweep import prepared
from typer.testing import CliRunner

from flapopt import checkpoints, publish
from flapopt.checkpoints import (
    CheckpointError,
    code_roots,
    decode,
    encode,
    open_checkpoint,
    record_from,
    record_text,
    source_hash,
)
from flapopt.cli import app
from flapopt.limits import WORKERS_PER_CPU, usable_cpus
from flapopt.optimize.executors import (
    CONNECT_TIMEOUT_S,
    LOST,
    DaskExecutor,
    PointContext,
    execute,
    scheduler_address,
)
from flapopt.optimize.sweep import Axis, PointOutcome, PointRecord, grid_plan
from flapopt.study import MAX_EXTENDS, load_study

from .conftest import DEVICES, ROOT
from .refusals import assert_refused, tree, write_inputs

runner = CliRunner()
LF1203 = DEVICES / "lf1203.yaml"
WIDTHS = ["4.5 mm", "4.857 mm", "5 mm"]
STATIC = {"problem": "static",
          "settings": {"voltage": {"start": "-100 V", "stop": "100 V", "step": "50 V"}}}
ORBIT = {"problem": "periodic", "settings": {
    "environment": "air", "kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
    "frequency": "37 Hz", "mesh": {"intervals": 120, "degree": 4}}}


def sweep(name: str = "sw", executor: dict | None = None, analysis: dict = STATIC,
          values: list[str] = WIDTHS, path: str = "wing.pitch_hinge.width") -> str:
    """A small sweep study (static: three points in about a second)."""
    settings = {"over": [{"path": path, "values": values}], "analysis": analysis}
    if executor is not None:
        settings["executor"] = executor
    return yaml.safe_dump({"name": name, "device": str(LF1203), "problem": "sweep",
                           "settings": settings})


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@dataclass
class Case:
    """What a refusal case prepares: its folder, and what to undo afterwards."""

    root: Path
    cleanup: list = field(default_factory=list)


def with_scheduler(address) -> callable:
    def setup(case: Case):
        write_inputs(case.root, {"s.yaml": sweep(executor={
            "kind": "dask", "scheduler": address(case) if callable(address) else address})})
        return ["run", "s.yaml", "--out", "out"], "settings.executor.scheduler"
    return setup


def with_workers(option: list[str] | None = None, setting=None) -> callable:
    def setup(case: Case):
        executor = None if setting is None else {"kind": "dask", "workers": setting}
        write_inputs(case.root, {"s.yaml": sweep(executor=executor)})
        named = "--workers" if option else "settings.executor.workers"
        return ["run", "s.yaml", "--out", "out", *(option or [])], named
    return setup


def silent_listener(case: Case) -> str:
    """An address where a socket accepts connections but never answers."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    case.cleanup.append(server.close)
    return f"tcp://127.0.0.1:{server.getsockname()[1]}"


def point(k: int, coords: dict | None = None, warm_size: int = 4
          ) -> tuple[PointRecord, np.ndarray]:
    """A finished point with outputs no solver gives (-1.8 - k degrees)."""
    outcome = PointOutcome(True, "converged", {"phi_start_deg": -1.8 - k,
                                               "rest_flap_angle_deg": None},
                           {"phi_start_deg": {"actuator.free_length": 12.5}}, ["flag"],
                           {"iterations": 3, "residual": 1e-12})
    record = PointRecord(k, coords or {"wing.pitch_hinge.width": 0.0045 + k * 1e-4},
                         outcome, "cold", 0.25)
    return record, np.linspace(0.0, 1.0, warm_size) + k


def store(case: Case, points: int = 3, warm_size: int = 4) -> Path:
    """A checkpoint of s.yaml's sweep (written by flapopt, the right study and code
    hashes) holding its first `points` points, as a run stopped at that point leaves it."""
    study = load_study(case.root / "s.yaml", KINDS)
    plan = grid_plan(prepared(study)[2])
    path = case.root / ".out.checkpoint"
    with checkpoints.claims():
        checkpoint, _ = open_checkpoint(path, plan_key(study), False, len(plan))
        for k in range(points):
            checkpoint.add(*point(k, plan.points[k], warm_size))
        checkpoint.close()
    return path


def with_store(damage, resume: bool = True, named: str = "--resume") -> callable:
    def setup(case: Case):
        write_inputs(case.root, {"s.yaml": sweep()})
        damage(case, store(case))
        return ["run", "s.yaml", "--out", "out", *(["--resume"] if resume else [])], named
    return setup


def set_row(column: str, value, idx: int = 1):
    def damage(case: Case, path: Path) -> None:
        with sqlite3.connect(path) as connection:
            connection.execute(f"UPDATE points SET {column} = ? WHERE idx = ?", (value, idx))
    return damage


def damage_middle_pages(case: Case, path: Path) -> None:
    """A store of large rows with pages in its middle overwritten."""
    path.unlink()
    store(case, warm_size=20_000)
    size = path.stat().st_size
    with path.open("r+b") as handle:
        handle.seek((size // 2) // 4096 * 4096)
        handle.write(np.random.default_rng(1).bytes(3 * 4096))


class Payload:
    """A pickle that creates a file when it is unpickled."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def pickled_rows(keep_format: bool):
    def damage(case: Case, path: Path) -> None:
        blob = pickle.dumps(Payload(case.root / "pwned"))
        with sqlite3.connect(path) as connection:
            connection.execute("UPDATE points SET record = ?, warm = ?", (blob, blob))
            if not keep_format:        # as the stores before JSON rows were
                connection.execute("DELETE FROM meta WHERE key = 'format'")
    return damage


def make_read_only(case: Case, path: Path) -> None:
    path.chmod(0o444)
    case.cleanup.append(lambda: path.chmod(0o644))


def hold_lock(lock_name: str) -> callable:
    """Another process holding a lock of the destination, as a running flapopt does."""
    def damage(case: Case, path: Path | None = None) -> None:
        lock = case.root / lock_name
        holder = subprocess.Popen(
            [sys.executable, "-c", "import sys, time; from pathlib import Path; "
             "from flapopt.publish import take_lock; "
             "held = take_lock(Path(sys.argv[1]), 0, 'testing'); print('held', flush=True); "
             "time.sleep(600)", str(lock)], stdout=subprocess.PIPE, text=True)
        case.cleanup.append(lambda: (holder.kill(), holder.wait()))
        assert holder.stdout.readline().strip() == "held"
    return damage


def linked(name: str, target: str) -> callable:
    def setup(case: Case):
        write_inputs(case.root, {"s.yaml": sweep()})
        (case.root / name).symlink_to(case.root / target)
        return ["run", "s.yaml", "--out", "out"], name
    return setup


def out_option(out) -> callable:
    def setup(case: Case):
        write_inputs(case.root, {"s.yaml": sweep()})
        return ["run", "s.yaml", "--out", out(case) if callable(out) else out], "--out"
    return setup


def chain(files: int, back_to: int | None = None) -> callable:
    """s0 extends s1 ... extends s{files-1}, which is a whole study (or, with
    `back_to`, extends s{back_to} again: a cycle)."""
    def setup(case: Case):
        studies = {f"s{k}.yaml": yaml.safe_dump({"name": f"s{k}", "extends": f"s{k + 1}.yaml"})
                   for k in range(files - 1)}
        last = {"name": "last", "device": str(LF1203), "problem": "static",
                "settings": {"voltage": {"start": "0 V", "stop": "10 V", "step": "10 V"}}}
        if back_to is not None:
            last = {"name": "last", "extends": f"s{back_to}.yaml"}
        studies[f"s{files - 1}.yaml"] = yaml.safe_dump(last)
        write_inputs(case.root, studies)
        blamed = f"s{MAX_EXTENDS - 1}.yaml" if back_to is None else f"s{files - 1}.yaml"
        return ["run", "s0.yaml", "--out", "out"], f"{blamed}: extends"
    return setup


#: case -> setup(Case) -> (CLI arguments, what the one error line names)
CASES = {
    # class 2: executors
    "scheduler_nothing_listens": with_scheduler(lambda case: f"tcp://127.0.0.1:{free_port()}"),
    "scheduler_no_protocol_separator": with_scheduler("tcp//x::"),
    "scheduler_port_out_of_range": with_scheduler("tcp://localhost:70000"),
    "scheduler_port_zero": with_scheduler("tcp://localhost:0"),
    "scheduler_unknown_protocol": with_scheduler("udp://localhost:8786"),
    "scheduler_bad_ipv6": with_scheduler("tcp://[zz::1]:8786"),
    "scheduler_with_a_path": with_scheduler("tcp://localhost:8786/status"),
    "scheduler_bad_host_name": with_scheduler("tcp://-bad-.example:8786"),
    "scheduler_empty": with_scheduler(""),
    "scheduler_a_number": with_scheduler(8786),
    "workers_option_zero": with_workers(["--workers", "0"]),
    "workers_option_negative": with_workers(["--workers", "-3"]),
    "workers_option_beyond_the_cpus": with_workers(["--workers", "100000"]),
    "workers_setting_beyond_the_cpus": with_workers(setting=WORKERS_PER_CPU * usable_cpus() + 1),
    "workers_setting_zero": with_workers(setting=0),
    "workers_setting_true": with_workers(setting=True),
    "workers_setting_text": with_workers(setting="2"),
    # class 3: checkpoints
    "resume_damaged_middle_pages": with_store(damage_middle_pages),
    "resume_record_not_json": with_store(set_row("record", "{not json")),
    "resume_record_wrong_type": with_store(set_row("record", json.dumps({"index": "one"}))),
    "resume_record_of_another_point": with_store(set_row("idx", 7)),
    "resume_warm_array_short": with_store(set_row("warm", json.dumps({"__ndarray__": {
        "dtype": "<f8", "shape": [4], "base64": base64.b64encode(b"\0" * 8).decode()}}))),
    "resume_warm_object_array": with_store(set_row("warm", json.dumps({"__ndarray__": {
        "dtype": "|O", "shape": [1], "base64": base64.b64encode(b"\0" * 8).decode()}}))),
    "resume_pickled_rows": with_store(pickled_rows(keep_format=True)),
    "resume_store_of_an_old_format": with_store(pickled_rows(keep_format=False)),
    "resume_read_only_store": with_store(make_read_only, named="read-only"),
    "fresh_run_keeps_a_read_only_store": with_store(make_read_only, resume=False,
                                                     named="read-only"),
    "store_locked_by_another_run": with_store(hold_lock(".out.checkpoint.lock"),
                                              resume=False, named="another flapopt run"),
    "store_a_dangling_link": linked(".out.checkpoint", "gone.sqlite"),
    "store_journal_a_link": linked(".out.checkpoint-journal", "gone.journal"),
    "store_lock_a_link": linked(".out.checkpoint.lock", "gone.lock"),
    "store_not_flapopts": lambda case: (
        write_inputs(case.root, {"s.yaml": sweep(), ".out.checkpoint": "my notes"}),
        (["run", "s.yaml", "--out", "out", "--resume"], "not a readable flapopt checkpoint"))[1],
    # class 5: destinations and environment
    "out_in_proc": out_option("/proc/flapopt-out"),
    "out_in_sys": out_option("/sys/flapopt/out"),
    "out_name_over_name_max": out_option("n" * 256),
    "out_name_over_name_max_with_suffixes": out_option("n" * 236),
    "out_name_in_multibyte_characters": out_option("é" * 120),   # 240 bytes
    "out_parent_name_over_name_max": out_option("p" * 256 + "/out"),
    "out_path_over_path_max": out_option(lambda case: str(case.root / "/".join(
        ["d" * 200] * 21) / "out")),
    "out_lock_a_link": linked(".out.lock", "gone.lock"),
    "out_staging_a_link": linked(".out.partial", "elsewhere"),
    "extends_chain_past_the_limit": chain(MAX_EXTENDS + 8),
    "extends_chain_of_960": chain(960),
    "extends_long_cycle": chain(12, back_to=3),
}


def test_at_least_twenty_five_cases():
    assert len(CASES) >= 25


@pytest.mark.parametrize("name", sorted(CASES))
def test_refused_before_anything_runs(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    case = Case(tmp_path)
    try:
        args, named = CASES[name](case)
        before = tree(tmp_path)
        clock = time.perf_counter()
        result = runner.invoke(app, args)
        elapsed = time.perf_counter() - clock
        assert_refused(result.exit_code, result.output, named, before, tmp_path,
                       result.exception)
        assert result.output.splitlines()[-1].startswith("error:"), "one line, the last"
        assert not (tmp_path / "pwned").exists(), "a stored row was unpickled"
        assert elapsed < CONNECT_TIMEOUT_S + 20, f"refused only after {elapsed:.0f} s"
    finally:
        for undo in case.cleanup:
            undo()


def test_a_scheduler_that_never_answers_is_given_the_stated_timeout(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    case = Case(tmp_path)
    try:
        args, named = with_scheduler(silent_listener)(case)
        before = tree(tmp_path)
        clock = time.perf_counter()
        result = runner.invoke(app, args)
        elapsed = time.perf_counter() - clock
    finally:
        for undo in case.cleanup:
            undo()
    assert_refused(result.exit_code, result.output, named, before, tmp_path,
                   result.exception)
    assert f"within {CONNECT_TIMEOUT_S:g} s" in result.output
    assert CONNECT_TIMEOUT_S - 0.5 < elapsed < CONNECT_TIMEOUT_S + 15


@pytest.mark.parametrize(("text", "address"), [
    ("tcp://10.0.0.5:8786", "tcp://10.0.0.5:8786"),
    ("10.0.0.5", "tcp://10.0.0.5:8786"),
    ("tls://scheduler.cluster.example:9000", "tls://scheduler.cluster.example:9000"),
    ("tcp://[::1]:8786", "tcp://[::1]:8786"),
    (" localhost:1 ", "tcp://localhost:1"),
])
def test_scheduler_addresses_accepted(text, address):
    assert scheduler_address(text) == address


# ---- checkpoints: the format, the lock, the hash ----

@pytest.mark.parametrize("value", [
    np.array([[1.5, np.nan], [np.inf, -0.0]]),
    np.arange(6, dtype=np.int32).reshape(3, 2, 1),
    np.array([1 + 2j, 3 - 4j]),
    np.array(True),
    np.zeros((0, 3)),
    np.asfortranarray(np.arange(12.0).reshape(3, 4)),
    np.arange(4.0).astype(">f8"),
])
def test_arrays_come_back_bitwise(value):
    back = decode(json.loads(json.dumps(encode(value))))
    assert back.dtype == value.dtype and back.shape == value.shape
    assert back.tobytes() == np.ascontiguousarray(value).tobytes()


@pytest.mark.parametrize("value", [object(), np.array(["text"]), {1: 2.0},
                                   np.array([object()])])
def test_only_plain_data_is_stored(value):
    with pytest.raises(TypeError):
        encode(value)


def test_records_come_back_equal():
    record, warm = point(2)
    back = record_from(record_text(record))
    assert back == record
    assert [decode(json.loads(json.dumps(encode([warm, None]))))[0].tolist()] == [warm.tolist()]


def test_the_source_hash_covers_the_problem_kinds(tmp_path):
    problems = Path(KINDS["sweep"].__file__).resolve().parent
    assert any(root == problems or root in problems.parents for root in code_roots())
    roots = [tmp_path / "flapopt", tmp_path / "problems"]
    write_inputs(tmp_path, {"flapopt/a.py": "x = 1\n", "problems/sweep.py": "y = 2\n"})
    before = source_hash(roots)
    (tmp_path / "problems" / "sweep.py").write_text("y = 3\n")
    assert source_hash(roots) != before
    (tmp_path / "problems" / "sweep.py").write_text("y = 2\n")
    assert source_hash(roots) == before
    (tmp_path / "problems" / "sweep.py").rename(tmp_path / "flapopt" / "sweep.py")
    assert source_hash(roots) != before          # the same file in the other root


def test_a_resume_after_the_problem_kinds_changed_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    case = Case(tmp_path)
    write_inputs(tmp_path, {"s.yaml": sweep()})
    store(case)
    extra = tmp_path / "edited_problems"     # as if a file were added to problems/
    write_inputs(extra, {"sweep.py": "edited = True\n"})
    before = tree(tmp_path)
    monkeypatch.setattr(checkpoints, "code_roots", lambda: [*code_roots(), extra])
    result = runner.invoke(app, ["run", "s.yaml", "--out", "out", "--resume"])
    assert_refused(result.exit_code, result.output, "flapopt's code changed", before,
                   tmp_path, result.exception)


def test_a_damaged_store_is_discarded_when_not_resuming(tmp_path, monkeypatch):
    """Starting afresh is what the user asks for by leaving out --resume."""
    monkeypatch.chdir(tmp_path)
    case = Case(tmp_path)
    write_inputs(tmp_path, {"s.yaml": sweep()})
    set_row("record", "{not json")(case, store(case))
    result = runner.invoke(app, ["run", "s.yaml", "--out", "out"])
    assert result.exit_code == 0, result.output
    assert "discarded the checkpoint of an earlier run" in result.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["executor"]["resumed_points"] == 0 and summary["converged_points"] == 3
    assert not (tmp_path / ".out.checkpoint").exists()


def test_a_resumed_store_gives_the_points_it_holds(tmp_path, monkeypatch):
    """Two points in the store (with outputs no solver would give): the resumed run
    computes the third only and reports the stored two as they were."""
    monkeypatch.chdir(tmp_path)
    write_inputs(tmp_path, {"s.yaml": sweep()})
    store(Case(tmp_path), points=2)
    result = runner.invoke(app, ["run", "s.yaml", "--out", "out", "--resume"])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["executor"]["resumed_points"] == 2
    assert summary["executor"]["computed_points"] == 1
    assert [p["outputs"]["phi_start_deg"] for p in summary["points"][:2]] == [-1.8, -2.8]
    assert summary["points"][2]["outputs"]["phi_start_deg"] != -3.8


def test_a_lock_that_cannot_be_created_is_an_error_not_a_held_lock():
    clock = time.perf_counter()
    with pytest.raises(publish.OutputError, match="cannot create the lock file"):
        publish.take_lock(Path("/proc/flapopt.lock"), 60.0, "testing")
    assert time.perf_counter() - clock < 1.0


def test_a_held_lock_is_waited_for_a_bounded_time_naming_its_holder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    case = Case(tmp_path)
    monkeypatch.setattr(publish, "LOCK_WAIT_S", 1.5)
    try:
        hold_lock(".out.lock")(case)
        holder_pid = json.loads((tmp_path / ".out.lock").read_text())["pid"]
        before = tree(tmp_path)
        clock = time.perf_counter()
        result = runner.invoke(app, ["static", str(LF1203), "--voltage", "0:10:10", "--out",
                                     "out"])
        elapsed = time.perf_counter() - clock
    finally:
        for undo in case.cleanup:
            undo()
    assert_refused(result.exit_code, result.output, f"process {holder_pid}", before,
                   tmp_path, result.exception)
    assert "waiting for process" in result.output and "after waiting 1.5 s" in result.output
    assert elapsed < 60


# ---- the environment: pint's cache, extends through links ----

@pytest.mark.parametrize("damage", [b"", b"\x80\x04not a pickle", b"\xae" * 100],
                         ids=["empty", "truncated", "garbage"])
def test_a_damaged_unit_cache_is_rebuilt(tmp_path, damage):
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    show = [sys.executable, "-m", "flapopt.cli", "show", str(LF1203)]
    first = subprocess.run(show, env=env, capture_output=True, text=True, timeout=120)
    assert first.returncode == 0, first.stderr
    cached = sorted((tmp_path / "cache" / "flapopt" / "pint").glob("*.pickle"))
    assert cached
    for path in cached:
        path.write_bytes(damage)
    again = subprocess.run(show, env=env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert again.stdout == first.stdout
    assert "could not be read" in again.stderr and "Traceback" not in again.stderr
    third = subprocess.run(show, env=env, capture_output=True, text=True, timeout=120)
    assert third.returncode == 0 and third.stderr == "", third.stderr   # rebuilt


def linked_study_tree(root: Path) -> None:
    """real/studies/a.yaml extends ../common/base.yaml, whose device is
    ../devices/d.yaml (LF1203); beside the links, decoys of the same relative names lead
    to LF07."""
    base = {"name": "base", "device": "../devices/d.yaml", **STATIC}
    write_inputs(root, {
        "real/studies/a.yaml": yaml.safe_dump({"name": "a", "extends": "../common/base.yaml"}),
        "real/common/base.yaml": yaml.safe_dump(base),
        "real/devices/d.yaml": LF1203.read_text(),
        "common/base.yaml": yaml.safe_dump(base),
        "devices/d.yaml": (DEVICES / "lf07.yaml").read_text(),
        "elsewhere/keep": ""})


@pytest.mark.parametrize("how", ["linked_folder", "linked_file"])
def test_extends_through_a_link_is_relative_to_the_real_file(tmp_path, monkeypatch, how):
    monkeypatch.chdir(tmp_path)
    linked_study_tree(tmp_path)
    if how == "linked_folder":
        (tmp_path / "studies").symlink_to(tmp_path / "real" / "studies")
        study = "studies/a.yaml"
    else:
        (tmp_path / "elsewhere" / "a.yaml").symlink_to(tmp_path / "real" / "studies" / "a.yaml")
        study = "elsewhere/a.yaml"
    loaded = load_study(study, KINDS)
    assert loaded.device.config.name == "LF1203"
    assert loaded.device_path == tmp_path / "real" / "devices" / "d.yaml"


# ---- subprocess runs: Dask, signals, concurrent runs, no orphans ----

def start(args: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "flapopt.cli", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)


def session_processes(session: int) -> list[psutil.Process]:
    found = []
    for process in psutil.process_iter():
        try:
            if os.getsid(process.pid) == session:
                found.append(process)
        except (ProcessLookupError, PermissionError, psutil.Error):
            continue
    return found


def assert_no_orphans(session: int) -> None:
    deadline = time.time() + 15
    while session_processes(session) and time.time() < deadline:
        time.sleep(0.2)
    left = [(p.pid, " ".join(p.cmdline())[:80]) for p in session_processes(session)]
    assert left == [], f"processes left behind: {left}"


def wait_for(condition, timeout: float, process: subprocess.Popen) -> None:
    deadline = time.time() + timeout
    while not condition():
        assert process.poll() is None, "the run ended too early"
        assert time.time() < deadline, "timed out"
        time.sleep(0.05)


def stored_points(path: Path) -> int:
    try:
        with sqlite3.connect(f"{path.as_uri()}?mode=ro", uri=True, timeout=1) as connection:
            return connection.execute("SELECT COUNT(*) FROM points").fetchone()[0]
    except sqlite3.Error:
        return 0


def orbit_sweep(tmp_path: Path, name: str, executor: dict | None = None,
                points: int = 8) -> Path:
    """A sweep of orbits (about a second each) over the pitch hinge's thickness."""
    write_inputs(tmp_path, {f"{name}.yaml": sweep(name, executor, ORBIT, [
        f"{23 + 0.5 * k} um" for k in range(points)], "wing.pitch_hinge.thickness")})
    return tmp_path / f"{name}.yaml"


def test_a_second_run_into_the_same_destination_is_refused(tmp_path):
    """The second run neither discards nor removes the first's live store; the first
    finishes complete. (The first is paused while the second tries, so that it is surely
    in the middle of its points.)"""
    orbit_sweep(tmp_path, "live")
    store_path = tmp_path / ".out.checkpoint"
    first = start(["run", "live.yaml", "--out", "out"], tmp_path)
    try:
        wait_for(lambda: stored_points(store_path) >= 1, 180, first)
        os.kill(first.pid, signal.SIGSTOP)
        done = stored_points(store_path)
        second = subprocess.run([sys.executable, "-m", "flapopt.cli", "run", "live.yaml",
                                 "--out", "out"], cwd=tmp_path, capture_output=True,
                                text=True, timeout=120)
        output = second.stdout + second.stderr
        assert second.returncode == 2, output
        errors = [line for line in output.splitlines() if line.startswith("error:")]
        assert len(errors) == 1 and "another flapopt run" in errors[0], output
        assert f"process {first.pid}" in errors[0], output
        assert "Traceback" not in output
        assert store_path.exists() and stored_points(store_path) == done
        os.kill(first.pid, signal.SIGCONT)
        out, _ = first.communicate(timeout=300)
    finally:
        first.kill()
    assert first.returncode == 0, out
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["complete"] and summary["converged_points"] == 8
    assert summary["executor"]["resumed_points"] == 0
    assert not store_path.exists()
    assert_no_orphans(first.pid)


@pytest.mark.parametrize(("moment", "sent"), [("cluster_start", signal.SIGINT),
                                             ("mid_run", signal.SIGINT),
                                             ("cluster_start", signal.SIGTERM)])
def test_a_signal_to_a_dask_run_stops_it_quietly(tmp_path, moment, sent):
    """A Ctrl-C at the terminal goes to the whole process group (and so may a SIGTERM):
    the run exits 128 + the signal, no worker prints a traceback, nothing is published,
    no process is left."""
    orbit_sweep(tmp_path, "dask", {"kind": "dask", "workers": 2, "chunk_size": 4})
    store_path = tmp_path / ".out.checkpoint"
    run = start(["run", "dask.yaml", "--out", "out"], tmp_path)
    try:
        if moment == "cluster_start":
            wait_for(lambda: any("spawn_main" in " ".join(p.cmdline()) for p in
                                 psutil.Process(run.pid).children(recursive=True)), 120, run)
        else:
            wait_for(lambda: stored_points(store_path) >= 1, 240, run)
        workers = [p for p in psutil.Process(run.pid).children(recursive=True)
                   if "spawn_main" in " ".join(p.cmdline())]
        clock = time.perf_counter()
        os.killpg(run.pid, sent)
        out, _ = run.communicate(timeout=60)
        elapsed = time.perf_counter() - clock
    finally:
        run.kill()
    assert run.returncode == 128 + sent, out
    assert "Traceback" not in out and "AssertionError" not in out and "KeyboardInterrupt" \
        not in out, out
    assert f"interrupted ({sent.name})" in out
    assert elapsed < 20, f"{elapsed:.1f} s to stop"
    assert not (tmp_path / "out").exists()
    assert workers, "no worker process was running when the signal was sent"
    assert_no_orphans(run.pid)


def test_no_more_workers_than_tasks(capsys):
    plan = grid_plan([Axis("drive.ac", (1.0, 2.0), "V")])        # one chunk
    executor = DaskExecutor(3)
    context = PointContext("tests.raising_point", "context", None, "raising")
    records, _ = execute(plan, context, executor)
    assert [r.outcome.outputs["square"] for r in records] == [1.0, 4.0]
    assert executor.workers == 1 and executor.requested == 3
    assert "3 Dask workers asked for, 1 task to run: starting 1" in capsys.readouterr().err


def test_nothing_left_to_run_starts_no_cluster(monkeypatch):
    plan = grid_plan([Axis("drive.ac", (1.0, 2.0), "V")])
    executor = DaskExecutor(2)
    monkeypatch.setattr(executor, "_connect", lambda tasks: pytest.fail("started"))
    context = PointContext("tests.raising_point", "context", None, "raising")
    assert list(executor.run(plan, context, {0, 1}, {})) == []
    assert executor.map(lambda c, item: item, context, []) == []


#: a cluster of one in-process worker, its scheduler's and worker's addresses printed
CLUSTER = """
import sys
from distributed import LocalCluster
cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp",
                       host="127.0.0.1", dashboard_address="127.0.0.1:0",
                       scheduler_kwargs={"dashboard": False})
worker = next(iter(cluster.workers.values()))
print(cluster.scheduler_address, worker.address, flush=True)
sys.stdin.read()
"""


def test_a_study_runs_on_the_cluster_at_its_scheduler(tmp_path, monkeypatch):
    """The scheduler's address is used; a worker's address is refused as not a
    scheduler."""
    cluster = subprocess.Popen([sys.executable, "-c", CLUSTER], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, text=True, cwd=ROOT,
                               start_new_session=True)
    try:
        scheduler, worker = cluster.stdout.readline().split()
        monkeypatch.chdir(tmp_path)
        write_inputs(tmp_path, {"s.yaml": sweep(executor={"kind": "dask",
                                                          "scheduler": scheduler}),
                                "w.yaml": sweep(executor={"kind": "dask",
                                                          "scheduler": worker})})
        result = runner.invoke(app, ["run", "s.yaml", "--out", "out"])
        assert result.exit_code == 0, result.output
        summary = json.loads((tmp_path / "out" / "summary.json").read_text())
        assert summary["executor"]["kind"] == "dask" and summary["converged_points"] == 3
        before = tree(tmp_path)
        refused = runner.invoke(app, ["run", "w.yaml", "--out", "other"])
        assert_refused(refused.exit_code, refused.output, "a Dask Worker answered", before,
                       tmp_path, refused.exception)
    finally:
        cluster.stdin.close()
        cluster.wait(timeout=60)
    assert_no_orphans(cluster.pid)


def test_points_of_a_lost_task_are_not_kept_in_the_checkpoint(tmp_path):
    """A task lost with the cluster is not a failure of its points: --resume computes
    them again."""
    plan = grid_plan([Axis("drive.ac", (1.0, 2.0, 3.0), "V")])

    class LosingExecutor:
        def run(self, plan, context, done, solutions):
            yield PointRecord(0, plan.points[0], PointOutcome(True, "fine", {"square": 1.0}),
                              "cold", 0.1), np.ones(2)
            for k in (1, 2):
                yield PointRecord(k, plan.points[k], PointOutcome(
                    False, "error: the task failed: scheduler-connection-lost", {},
                    flags=[LOST]), "none", 0.0), None

    with checkpoints.claims():
        checkpoint, _ = open_checkpoint(tmp_path / ".c.checkpoint", "key", False, 3)
        records, _ = execute(plan, None, LosingExecutor(), checkpoint)
        assert [r.outcome.ok for r in records] == [True, False, False]
        assert checkpoint.counts_by_run() == {1: 1}
        checkpoint.close()


def test_a_signal_turned_into_an_error_inside_casadi_exits_as_the_signal(tmp_path,
                                                                           monkeypatch):
    """A SIGTERM that lands inside a CasADi call comes back as a RuntimeError (CasADi wraps
    the KeyboardInterrupt its callback raised); the run still exits 143 with one line and
    no traceback, and publishes nothing."""
    from flapopt.problems import static

    from flapopt import interrupts

    def solve_then_signal(study):
        try:
            interrupts._handler(signal.SIGTERM, None)
        except interrupts.Interrupted as err:
            raise RuntimeError("Error in Function::call for 'peak_phi' [MXFunction]: "
                               "KeyboardInterrupt") from err

    monkeypatch.setattr(static, "solve", solve_then_signal)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["static", str(LF1203), "--voltage",
                                      "0:10:10", "--out", str(out)])
    assert result.exit_code == 143, result.output
    assert "interrupted (SIGTERM)" in result.output and "Traceback" not in result.output
    assert not out.exists()


def test_a_live_runs_store_that_cannot_be_read_now_names_the_run(tmp_path, monkeypatch):
    """A store held by another live run is that run's, even when another connection
    cannot read it at this moment (its writer stopped inside a transaction, SQLite
    'database is locked'): the refusal names the run, not an unreadable file (seen under
    load in test_a_second_run_into_the_same_destination_is_refused)."""
    store = tmp_path / ".out.checkpoint"
    store.write_bytes(b"not readable right now")
    monkeypatch.setattr(publish, "lock_holder", lambda path: "process 4242 on this host")
    with pytest.raises(CheckpointError, match=r"another flapopt run \(process 4242"):
        open_checkpoint(store, "hash", resume=False, points=3)
    assert store.read_bytes() == b"not readable right now"
