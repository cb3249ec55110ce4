"""The build cache (`flapopt.build_cache`): a model read back from it equals the built one
(its Functions, its linearisation, the orbit it solves); a changed device structure,
option or source is a new entry; an entry
that is not whole is rebuilt, never trusted; a folder that cannot be written is a note;
the least recently used entries go past the size limit; clearing removes only flapopt's
files; a second run of a study reads every build back and gives the same results."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from flapopt import build_cache
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.linear import Linearizer
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.build_cache import CACHE_ENV, FunctionCache, function_cache, read_entry
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import cached_model

ROOT = Path(__file__).resolve().parents[1]
OPTIONS = ("air", "linearised", "linear", "quasi_steady")


@pytest.fixture
def folder(tmp_path, monkeypatch) -> Path:
    """An empty cache folder of this test's own."""
    path = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(path))
    return path


def evaluations(model, p: np.ndarray) -> list[np.ndarray]:
    """The model's Functions at one state, drive and parameter vector."""
    rng = np.random.default_rng(3)
    q, qd = 0.1 * rng.standard_normal(model.n), rng.standard_normal(model.n)
    state = np.concatenate([q, qd])
    return [np.asarray(value, dtype=float) for value in (
        model.state_derivative(state, 40.0, p), model.outputs(q, qd, 40.0, p),
        model.derived_parameters(p), model.mass_matrix(q, p), model.kinetic(q, qd, p),
        model.potential(q, p), model.reference_coordinates(p))]


def test_a_model_read_back_equals_the_built_one(folder, lf1203):
    built = cached_model(lf1203, *OPTIONS)
    cache = function_cache()
    assert (cache.stats.misses, cache.stats.hits) == (1, 0)
    read = cached_model(lf1203, *OPTIONS)
    assert (cache.stats.misses, cache.stats.hits) == (1, 1)
    assert [e.name for e in cache.entries()] == [e.name for e in folder.iterdir()
                                                 if e.name.endswith(".casadi-entry")]
    for field in ("name", "coordinates", "parameter_names", "output_names", "derived_names"):
        assert getattr(read, field) == getattr(built, field)
    np.testing.assert_array_equal(read.coordinate_scales, built.coordinate_scales)
    p = built.parameter_vector(lf1203.parameters)
    for a, b in zip(evaluations(read, p), evaluations(built, p), strict=True):
        np.testing.assert_array_equal(a, b)
    # the symbols of a read-back model serve the symbolic uses (linearisation)
    q_eq = np.asarray(built.reference_coordinates(p)).ravel()
    a, b = (Linearizer(m).at(q_eq, 75.0, p) for m in (read, built))
    np.testing.assert_array_equal(a.K, b.K)
    np.testing.assert_array_equal(a.C, b.C)


def test_a_changed_model_or_source_is_a_new_entry(folder, lf1203, lf07, monkeypatch):
    cache = function_cache()
    cached_model(lf1203, *OPTIONS)
    cached_model(lf1203, "air", "exact", "linear", "quasi_steady")     # other kinematics
    cached_model(lf07, "vacuum", "exact", "linear", None)              # another kind
    rectangular = Device.from_config(load_device(ROOT / "configs" / "devices"
                                                 / "lf1203_rectangular.yaml"))
    assert rectangular.kind is lf1203.kind
    cached_model(rectangular, *OPTIONS)                     # same kind, another planform
    assert (cache.stats.misses, cache.stats.hits) == (4, 0)
    monkeypatch.setattr(build_cache, "_SOURCE_DIGEST", "an edited flapopt")
    cached_model(lf1203, *OPTIONS)
    assert (cache.stats.misses, cache.stats.hits) == (5, 0)
    assert len(cache.entries()) == 5


def test_a_read_back_model_solves_the_same_orbit(folder, lf1203):
    built = cached_model(lf1203, *OPTIONS)
    read = cached_model(lf1203, *OPTIONS)
    assert function_cache().stats.hits == 1
    mesh = CollocationMesh(20, 4)
    drive, p = Drive(37.0, 75.0, 75.0), built.parameter_vector(lf1203.parameters)
    rest = np.asarray(built.reference_coordinates(p)).ravel()
    solvers = [PeriodicOrbitSolver(model, mesh) for model in (built, read)]
    a, b = (solver.solve(drive, p, solver.linear_guess(drive, p, rest)) for solver in solvers)
    assert a.converged and b.converged and a.iterations == b.iterations
    np.testing.assert_array_equal(a.z, b.z)
    np.testing.assert_array_equal(solvers[0].monodromy(a), solvers[1].monodromy(b))


def square_and_cube(calls: list) -> tuple[dict[str, ca.Function], dict]:
    calls.append(1)
    x = ca.SX.sym("x")
    return {"square": ca.Function("square", [x], [x**2]),
            "cube": ca.Function("cube", [x], [x**3])}, {"built": "here"}


def corrupt_payload(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[-10] = ord("a") if data[-10] != ord("a") else ord("b")
    path.write_bytes(bytes(data))


def truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def garble_header(path: Path) -> None:
    path.write_bytes(b"not json\n" + path.read_bytes().split(b"\n", 1)[1])


def other_casadi(path: Path) -> None:
    header, payload = path.read_bytes().split(b"\n", 1)
    fields = json.loads(header)
    fields["casadi"] = "0.0.1"
    path.write_bytes(json.dumps(fields).encode() + b"\n" + payload)


@pytest.mark.parametrize("damage", [corrupt_payload, truncate, garble_header, other_casadi,
                                    lambda path: path.write_bytes(b"")])
def test_an_entry_that_is_not_whole_is_rebuilt(tmp_path, capsys, damage):
    cache, calls = FunctionCache(tmp_path), []
    cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    (entry,) = cache.entries()
    damage(entry)
    functions, meta = cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    assert len(calls) == 2 and cache.stats.rebuilt == 1
    assert f"build cache: {entry.name} unreadable" in capsys.readouterr().err
    assert float(functions["cube"](2.0)) == 8.0 and meta == {"built": "here"}
    read, meta = read_entry(entry, cache.key("test", ["x"]))      # replaced by a whole one
    assert float(read["square"](3.0)) == 9.0
    cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    assert len(calls) == 2 and cache.stats.hits == 1


def test_the_note_names_the_unreadable_entry(tmp_path, capsys):
    cache, calls = FunctionCache(tmp_path), []
    cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    (entry,) = cache.entries()
    corrupt_payload(entry)
    cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    err = capsys.readouterr().err
    assert f"build cache: {entry.name} unreadable (contents do not match their checksum)" \
        in err and "rebuilding it" in err


def test_a_folder_that_cannot_be_written_is_a_note(tmp_path, capsys):
    blocked = tmp_path / "a file"
    blocked.write_text("not a folder")
    cache, calls = FunctionCache(blocked / "cache"), []
    for _ in range(2):
        functions, _ = cache.fetch("test", ["x"], lambda: square_and_cube(calls))
        assert float(functions["square"](4.0)) == 16.0
    assert len(calls) == 2 and cache.stats.unwritten == 2
    assert capsys.readouterr().err.count("build cache: cannot write") == 1
    assert blocked.read_text() == "not a folder"


def test_keys_separate_kinds_and_parts(tmp_path):
    cache = FunctionCache(tmp_path)
    keys = {cache.key("a", ["x", "y"]), cache.key("a", ["xy"]), cache.key("b", ["x", "y"]),
            cache.key("a", [b"x", b"y"]) + "bytes"}
    assert len(keys) == 4 and cache.key("a", ["x"]) == cache.key("a", ["x"])


def test_least_recently_used_entries_go_past_the_limit(tmp_path):
    cache, calls = FunctionCache(tmp_path), []
    for name in ("old", "used", "new"):
        cache.fetch("test", [name], lambda: square_and_cube(calls))
    size = cache.entries()[0].stat().st_size
    now = time.time()
    for age, name in ((300, "old"), (200, "used"), (100, "new")):
        path = cache.path(cache.key("test", [name]))
        os.utime(path, (now - age, now - age))
    cache.fetch("test", ["used"], lambda: square_and_cube(calls))       # a hit: now recent
    cache.limit_bytes = 2.5 * size
    removed = cache.prune()
    assert [p.name for p in removed] == [cache.path(cache.key("test", ["old"])).name]
    assert len(cache.entries()) == 2 and len(calls) == 3


def test_clearing_removes_only_what_flapopt_wrote(tmp_path):
    cache, calls = FunctionCache(tmp_path), []
    cache.fetch("test", ["x"], lambda: square_and_cube(calls))
    (tmp_path / "notes.txt").write_text("the user's")
    (tmp_path / ".notes.txt.tmp").write_text("the user's too")
    killed = cache.path(cache.key("test", ["y"]))     # a write killed before its rename
    (tmp_path / f".{killed.name}.k3j2.tmp").write_text("half")
    assert cache.clear() == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == [".notes.txt.tmp", "notes.txt"]


def test_concurrent_builds_leave_one_whole_entry(tmp_path):
    calls: list = []

    def slow_build():
        time.sleep(0.2)
        return square_and_cube(calls)

    results = []
    threads = [threading.Thread(target=lambda: results.append(
        FunctionCache(tmp_path).fetch("test", ["x"], slow_build))) for _ in range(3)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(results) == 3 and all(float(f["square"](5.0)) == 25.0 for f, _ in results)
    (entry,) = FunctionCache(tmp_path).entries()
    read_entry(entry, FunctionCache(tmp_path).key("test", ["x"]))
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_off_builds_every_time(monkeypatch, lf1203):
    monkeypatch.setenv(CACHE_ENV, "off")
    assert function_cache().directory is None
    calls: list = []
    function_cache().fetch("test", ["x"], lambda: square_and_cube(calls))
    function_cache().fetch("test", ["x"], lambda: square_and_cube(calls))
    assert len(calls) == 2


def run(study: Path, out: Path, cache: Path) -> str:
    done = subprocess.run([sys.executable, "-m", "flapopt.cli", "run", str(study), "--out",
                           str(out)], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, CACHE_ENV: str(cache)})
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_a_second_run_reads_every_build_back(tmp_path):
    study = ROOT / "configs" / "studies" / "lf1203_periodic.yaml"
    first = run(study, tmp_path / "first", tmp_path / "cache")
    second = run(study, tmp_path / "second", tmp_path / "cache")
    counts = [re.search(r"build cache: (\d+) of (\d+) builds read back .*, (\d+) built", out)
              .groups() for out in (first, second)]
    (hits_1, total_1, built_1), (hits_2, total_2, built_2) = (map(int, c) for c in counts)
    assert hits_1 == 0 and built_1 == total_1 == 1       # the study's model
    assert hits_2 == total_2 == total_1 and built_2 == 0
    a, b = ((tmp_path / d / "points.csv").read_text() for d in ("first", "second"))
    assert a == b
