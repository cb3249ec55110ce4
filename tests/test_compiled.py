"""Compiled kernels (`flapopt.compiled`): bitwise the virtual machine's values; the cache
hit, a miss on a changed graph, a damaged entry rebuilt, no compiler (the virtual
machine, with a note), the background compiler of `auto`; and the design NLP solving to
the same iterate with compiled kernels."""

import hashlib
import json
import os
import subprocess
import sys
import time

import casadi as ca
import numpy as np
import pytest

from flapopt import compiled
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem

from .conftest import ROOT
from .oscillator import oscillator


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(compiled.CACHE_ENV, str(tmp_path))
    return tmp_path / "compiled"


def function(scale: float = 2.0) -> ca.Function:
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y")
    return ca.Function("kernel", [x, y], [ca.sin(x) * y ** 2 + scale * ca.exp(x[0] * y),
                                          ca.jacobian(ca.sumsqr(x) * y, x)])


ARGS = ([0.3, -1.2, 2.0], 0.7)


def outputs(f: ca.Function) -> list[np.ndarray]:
    return [np.asarray(v.full()) for v in f(*ARGS)]


def libraries(cache) -> list:
    return sorted(cache.glob("*.so"))


def test_compiled_values_are_bitwise_the_virtual_machines_and_hit_the_cache(cache):
    first = compiled.Compiler({"k": function()}, mode="on")
    ready = first.ready()
    assert set(ready) == {"k"} and first.notes == []
    for a, b in zip(outputs(ready["k"]), outputs(function()), strict=True):
        np.testing.assert_array_equal(a, b)
    [library] = libraries(cache)
    stamp = library.stat().st_mtime_ns
    again = compiled.Compiler({"k": function()}, mode="on")     # a hit: nothing compiled
    assert set(again.ready()) == {"k"} and library.stat().st_mtime_ns == stamp
    assert libraries(cache) == [library]


def test_a_changed_graph_is_another_entry_and_both_load_in_one_process(cache):
    a = compiled.Compiler({"k": function(2.0)}, mode="on").ready()["k"]
    b = compiled.Compiler({"k": function(3.0)}, mode="on").ready()["k"]
    assert len(libraries(cache)) == 2 and a.name() != b.name()   # one symbol per version
    np.testing.assert_array_equal(outputs(a)[0], outputs(function(2.0))[0])
    np.testing.assert_array_equal(outputs(b)[0], outputs(function(3.0))[0])


@pytest.mark.parametrize("damage", ["truncate", "flip"])
def test_a_damaged_entry_is_rebuilt(cache, damage):
    compiled.Compiler({"k": function()}, mode="on").ready()
    [library] = libraries(cache)
    data = library.read_bytes()
    damaged = library.with_suffix(".damaged")   # a new file over the library: this
    damaged.write_bytes(data[:100] if damage == "truncate"   # process may still map it
                        else data[:-64] + bytes(b ^ 0xFF for b in data[-64:]))
    os.replace(damaged, library)
    rebuilt = compiled.Compiler({"k": function()}, mode="on")
    assert any("damaged" in note for note in rebuilt.notes)
    rebuilt.ready()
    record = json.loads(library.with_suffix(".json").read_text())
    assert record["sha256"] == hashlib.sha256(library.read_bytes()).hexdigest()
    np.testing.assert_array_equal(outputs(rebuilt.ready()["k"])[0], outputs(function())[0])


def test_no_compiler_leaves_the_virtual_machine_with_a_note(cache, monkeypatch, capsys):
    monkeypatch.setenv("CC", "no-such-compiler-anywhere")
    missing = compiled.Compiler({"k": function()}, mode="on")
    assert missing.ready() == {}
    assert "no C compiler" in capsys.readouterr().err
    assert libraries(cache) == []


def test_a_failing_compiler_leaves_the_virtual_machine_with_a_note(cache, monkeypatch,
                                                                   capsys):
    monkeypatch.setenv("CC", "false")
    failing = compiled.Compiler({"k": function()}, mode="on")
    assert failing.ready() == {}
    assert "could not compile k" in capsys.readouterr().err


def test_off_compiles_nothing(cache):
    assert compiled.Compiler({"k": function()}, mode="off").ready() == {}
    assert not cache.exists()


def test_auto_compiles_after_the_run_for_the_next_runs(cache, tmp_path):
    """`auto` with a cold cache: the run goes on with the virtual machine and nothing is
    compiled while it runs; once it has exited the background compiler fills the cache,
    which the next run uses (here the run is a child process)."""
    code = ("import casadi as ca\n"
            "from flapopt import compiled\n"
            "from tests.test_compiled import function\n"
            "c = compiled.Compiler({'k': function(), 'm': function(5.0)}, mode='auto')\n"
            "assert c.ready() == {}\n"
            "print('RUNNING', flush=True)\n"
            "import time; time.sleep(3)\n"
            "assert not list(compiled.cache_directory().glob('*.so'))\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, env={**os.environ, compiled.CACHE_ENV: str(tmp_path)})
    assert run.returncode == 0, run.stderr
    assert "compiled for the next runs" in run.stderr
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (len(libraries(cache)) < 2
                                           or list(cache.glob("*.job"))):
        time.sleep(0.5)
    warm = compiled.Compiler({"k": function(), "m": function(5.0)}, mode="auto")
    assert set(warm.ready()) == {"k", "m"} and warm.notes == []


def test_an_invalid_mode_names_the_variable(monkeypatch):
    monkeypatch.setenv(compiled.MODE_ENV, "sometimes")
    with pytest.raises(ValueError, match="FLAPOPT_COMPILE: expected auto, on or off"):
        compiled.mode()


def test_the_design_nlp_with_compiled_kernels_takes_the_same_steps(cache, monkeypatch):
    """The oscillator's design NLP solved with compiled kernels reaches bitwise the
    iterate of the virtual machine's."""
    model, p = oscillator()
    solver = PeriodicOrbitSolver(model, CollocationMesh(8, 3))
    variables = [DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4, log=True),
                 DesignVariable("drive.frequency", 10.0, 60.0, 31.0, 30.0)]
    drive = Drive(31.0, 0.0, 40.0)
    orbit = solver.solve(drive, p, np.zeros(solver.size))
    solutions = {}
    for mode in ("off", "on"):
        monkeypatch.setenv(compiled.MODE_ENV, mode)
        problem = DesignProblem(model, variables, "lift", Limits(min_mean_lift=1e-12),
                                solver=solver)
        assert (problem.ipopt.graph is problem.form) == (mode == "off")
        x0 = problem.initial_x({"k": 5e-5, "drive.frequency": 31.0}, orbit.z)
        solutions[mode] = problem.solve(x0, p, drive)
    assert solutions["on"].success
    np.testing.assert_array_equal(solutions["on"].x, solutions["off"].x)
    assert solutions["on"].iterations == solutions["off"].iterations


def test_a_function_compiled_with_its_jacobian_provides_it(cache):
    """The library of a Function named in `with_jacobian` exports its Jacobian, which the
    loaded Function gives bitwise as the virtual machine's; it is another entry than the
    Function compiled alone."""
    plain = compiled.Compiler({"k": function()}, mode="on").ready()["k"]
    with_jacobian = compiled.Compiler({"k": function()}, frozenset({"k"}),
                                      mode="on").ready()["k"]
    assert len(libraries(cache)) == 2 and plain.name() != with_jacobian.name()
    reference = function().jacobian()
    arguments = [*ARGS, *(np.asarray(v.full()) for v in function()(*ARGS))]
    for a, b in zip(with_jacobian.jacobian()(*arguments), reference(*arguments),
                    strict=True):
        np.testing.assert_array_equal(np.asarray(a.full()), np.asarray(b.full()))


def test_the_period_map_on_compiled_dynamics_agrees_with_the_virtual_machine(
        cache, monkeypatch):
    """The closure check and the period map integrated on the compiled right-hand side
    and Jacobian (the cache warm) agree with the virtual machine's within the
    integration tolerance: only CVODES's rounding of its Newton matrix differs."""
    from flapopt.analysis.simulation import PeriodIntegrator

    model, p = oscillator()
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    drive = Drive(31.0, 0.5, 40.0)
    orbit = solver.solve(drive, p, np.zeros(solver.size))
    assert orbit.converged, orbit.status
    monkeypatch.setenv(compiled.MODE_ENV, "off")
    machine = PeriodIntegrator(model)
    monkeypatch.setenv(compiled.MODE_ENV, "on")
    native = PeriodIntegrator(model)
    assert machine.compiled is None and native.compiled is not None
    z0 = orbit.z[:2]
    swing = np.ptp(machine.run(z0, drive, p), axis=1).max()
    np.testing.assert_allclose(native.run(z0, drive, p), machine.run(z0, drive, p),
                               rtol=0, atol=1e-8 * swing)
    assert native.closure_error(orbit) == pytest.approx(machine.closure_error(orbit),
                                                        abs=1e-8)
    assert native.closure_error(orbit) < 1e-5


def test_an_identity_stands_for_the_graph_in_the_key(cache):
    """A Function keyed by an identity hits its entry whatever object carries it, and
    another identity is another entry."""
    first = compiled.Compiler({"k": function(2.0)}, mode="on", identities={"k": "a"})
    first.ready()
    [library] = libraries(cache)
    stamp = library.stat().st_mtime_ns
    again = compiled.Compiler({"k": function(2.0)}, mode="on", identities={"k": "a"})
    assert set(again.ready()) == {"k"} and library.stat().st_mtime_ns == stamp
    other = compiled.Compiler({"k": function(2.0)}, mode="on", identities={"k": "b"})
    other.ready()
    assert len(libraries(cache)) == 2
    assert first.ready()["k"].name() != other.ready()["k"].name()
    assert compiled.key_of(function(2.0), "cc", identity="a") \
        != compiled.key_of(function(2.0), "cc")


def test_the_kernels_identities_follow_what_they_are_derived_from(monkeypatch):
    """The design NLP's kernels are keyed by the functions they are derived from: the
    same problem built twice gives the same identities; another limit row or another
    collocation degree, other ones."""
    monkeypatch.setenv(compiled.MODE_ENV, "off")
    model, _ = oscillator()
    variables = [DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4, log=True),
                 DesignVariable("drive.frequency", 10.0, 60.0, 31.0, 30.0)]

    def identities(limits: Limits, degree: int = 3) -> dict[str, str]:
        solver = PeriodicOrbitSolver(model, CollocationMesh(8, degree))
        form = DesignProblem(model, variables, "lift", limits, solver=solver).form
        assert set(form.identities) == set(form.kernels)
        return form.identities

    base = identities(Limits(min_mean_lift=1e-12))
    assert identities(Limits(min_mean_lift=1e-12)) == base
    assert identities(Limits(min_mean_lift=1e-12, min_lift_to_weight=1e-9)) != base
    assert identities(Limits(min_mean_lift=1e-12), degree=4) != base


def sized(name: str, terms: int) -> ca.Function:
    """A Function of about `terms` x 3 instructions."""
    x = ca.SX.sym("x", 2)
    return ca.Function(name, [x], [sum(ca.sin(k * x[0]) * x[1] for k in range(1, terms))])


def gated_compiler(folder):
    """A compiler script in `folder` that logs what it compiles and starts only once the
    file `go` exists: (script, log, go)."""
    log, go = folder / "log", folder / "go"
    script = folder / "logging-cc"
    script.write_text("#!/bin/sh\n"
                      f'if [ "$1" = "--version" ]; then exec cc --version; fi\n'
                      f'for a in "$@"; do case "$a" in *.c) echo "$a" >> {log};; esac; done\n'
                      f"while [ ! -e {go} ]; do sleep 0.05; done\n"
                      'exec cc "$@"\n')
    script.chmod(0o755)
    return script, log, go


@pytest.fixture
def logging_compiler(tmp_path, monkeypatch):
    """CC: `gated_compiler` (the test creates `go`), with a queue of the test's own
    whatever threads an earlier test left."""
    script, log, go = gated_compiler(tmp_path)
    monkeypatch.setenv("CC", str(script))
    monkeypatch.setattr(compiled, "COMPILATIONS", compiled.Compilations())
    yield log, go
    go.touch()    # a failed test leaves no compiler waiting


def compiled_names(log) -> list[str]:
    return [line.rsplit("_", 1)[0] for line in log.read_text().split()]


def test_on_compiles_while_the_run_goes_on_and_waits_at_first_use(cache,
                                                                  logging_compiler):
    """`on` with a cold cache: the Compiler returns at once with its Functions compiling,
    `ready(wait=False)` gives none of them yet, `ready()` waits for them."""
    log, go = logging_compiler
    compiler = compiled.Compiler({"k": function(), "m": function(5.0)}, mode="on")
    assert compiler.compiling and compiler.ready(wait=False) == {}
    go.touch()
    assert set(compiler.ready()) == {"k", "m"} and not compiler.compiling
    assert sorted(compiled_names(log)) == ["kernel", "kernel"]


def test_the_costliest_function_is_compiled_first_across_compilers(cache, monkeypatch,
                                                                   logging_compiler):
    """One compiler at a time: of what waits, the costliest Function goes first,
    whichever Compiler asked for it; a Function already compiling for one Compiler is
    not compiled again for another."""
    monkeypatch.setattr(compiled, "workers", lambda: 1)
    log, go = logging_compiler
    first = compiled.Compiler({"small": sized("small", 3), "big": sized("big", 200)},
                              mode="on")
    deadline = time.monotonic() + 30
    while not log.exists() and time.monotonic() < deadline:
        time.sleep(0.02)      # the compiler has taken the first entry
    assert log.exists()
    second = compiled.Compiler({"medium": sized("medium", 40), "big": sized("big", 200)},
                               mode="on")
    go.touch()
    assert set(first.ready()) == {"small", "big"} and set(second.ready()) == {"medium",
                                                                            "big"}
    assert compiled_names(log) == ["big", "medium", "small"]
    assert first.ready()["big"].name() == second.ready()["big"].name()


def test_plain_functions_are_compiled_without_optimisation_as_another_entry(cache):
    """A Function named in `plain` is compiled with -O0, its record says so, and it is
    another entry than the same Function compiled optimised; the values are the same."""
    hot = compiled.Compiler({"k": function()}, mode="on").ready()["k"]
    plain = compiled.Compiler({"k": function()}, plain=frozenset({"k"}),
                              mode="on").ready()["k"]
    assert hot.name() != plain.name()
    flags = {json.loads(path.read_text())["flags"][0] for path in cache.glob("*.json")}
    assert flags == {"-Og", "-O0"}
    for a, b in zip(outputs(plain), outputs(hot), strict=True):
        np.testing.assert_array_equal(a, b)


def test_a_forked_child_compiles_what_its_parent_was_compiling(cache, logging_compiler):
    """A process forked while its kernels compile (`on`) has none of the parent's
    threads: its `ready()` compiles them itself (or takes the parent's library)
    instead of waiting for ever."""
    import signal

    log, go = logging_compiler
    compiler = compiled.Compiler({"k": function()}, mode="on")
    assert compiler.compiling
    child = os.fork()
    if child == 0:    # pragma: no cover - the child reports by its exit code
        signal.alarm(60)
        try:
            ok = set(compiler.ready()) == {"k"}
        finally:
            os._exit(0 if ok else 1)
    go.touch()
    assert set(compiler.ready()) == {"k"}
    _, status = os.waitpid(child, 0)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0


def test_what_waits_is_not_compiled_at_exit(tmp_path):
    """A process that exits (here after its work, as after Ctrl-C) with kernels still
    waiting to compile does not compile them: only the one being compiled finishes."""
    script, log, go = gated_compiler(tmp_path)
    code = ("import os, threading, time\n"
            "from flapopt import compiled\n"
            "from tests.test_compiled import sized\n"
            "compiled.workers = lambda: 1\n"
            "c = compiled.Compiler({n: sized(n, 3 + 10 * i) for i, n in "
            "enumerate(['a', 'b', 'c'])}, mode='on')\n"
            f"while not os.path.exists({str(log)!r}): time.sleep(0.02)\n"
            f"threading.Timer(1.0, lambda: open({str(go)!r}, 'w').close()).start()\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, timeout=120,
                         env={**os.environ, compiled.CACHE_ENV: str(tmp_path),
                              "CC": str(script)})
    assert run.returncode == 0, run.stderr
    assert compiled_names(log) == ["c"]       # the costliest, being compiled at exit
    assert len(list((tmp_path / "compiled").glob("*.so"))) == 1
