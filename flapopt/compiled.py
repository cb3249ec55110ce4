"""CasADi Functions compiled to machine code, kept between runs (`FLAPOPT_COMPILE`).

CasADi generates C for a Function, the system C compiler (`cc`, or `CC`) builds a shared
library, and CasADi loads it back as an external Function: the same operations in the
same order as its virtual machine, so the values are bitwise the same, only 5-13x faster
for the design NLP's kernels. A library is kept in the per-user cache folder
(`FLAPOPT_CACHE_DIR`/compiled, else `~/.cache/flapopt/compiled`), named by a hash of the
Function's serialised graph, the CasADi version and the compiler and its flags: a changed
graph is another entry, and each library exports its Function under a name that carries
the hash, so a process never loads two versions of one symbol. An entry is compiled to a
temporary file and renamed into place under its lock (`filelock`), with a record of the
library's SHA-256 beside it; a library that does not match its record, or does not load,
is rebuilt. A compiler that is missing or fails leaves the Function to the virtual
machine, with a note, never an error. A Function whose user differentiates it (CVODES
takes the Jacobian of its right-hand side) is compiled with its Jacobian, which the
loaded Function then provides (`jac_<symbol>` in the same library).

`FLAPOPT_COMPILE`:
- `off`: the virtual machine only;
- `on`: compile what is not in the cache before using it: the compilers start at once,
  in parallel (one per core, the largest Function first, across every Compiler of the
  process), and the run waits when it first needs a Function still compiling;
- `auto` (default): use what the cache holds; what it does not is compiled for the next
  runs by a background process that waits until this run has exited and then compiles
  at the lowest CPU priority (`nice 19`) — so a cold cache never makes a run slower than
  the virtual machine would. (Compiling while the run solved, even at nice 19, made the
  hover study's single solve 1.33x slower on this two-thread machine,
  benchmarks/compile_rule.py.) Libraries another process finishes while the run goes on
  are taken up before the next solve (`Compiler.ready`): the values are bitwise the
  same.

Optimisation: a Function on a solver's hot path (the design NLP's Lagrangian Hessians,
the period map's right-hand side) is compiled with -Og; the others (`Compiler(plain=...)`)
with -O0, at a third to a fifth of the compile time, where their speed does not show in
a solve. Measured on the hover study (2026-12-25, two cores; benchmarks/compile_rule.py,
the run's time with a cold cache less a warm one): 20 s with every kernel at -Og and the
period map's Function compiled after the NLP's kernels; 10.6-12.5 s (two runs) with the Hessians at
-Og (the interval Hessian takes 10 s, the design Hessian 4.5 s, the period map 6.5 s)
and everything compiling at once. The solve from the study's initial design: 4.58 s with
every kernel at -Og, 4.75 s with the Hessians only, 5.28 s with none (-O0 throughout; the
same 105 iterations to bitwise the same optimum in all three). The closure check of an
orbit takes 8.9 ms on the period map compiled with -Og and 18 ms with -O0
(benchmarks/closure_check.py), so that one stays optimised.
"""

from __future__ import annotations

import hashlib
import heapq
import itertools
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterable
from concurrent.futures import Future
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import casadi as ca
import filelock

Mode = Literal["auto", "on", "off"]
MODE_ENV = "FLAPOPT_COMPILE"
CACHE_ENV = "FLAPOPT_CACHE_DIR"
#: a hot Function's optimisation: -Og is as fast as -O1 for these straight-line kernels
#: at a third of its compile time (hover's Hessian kernel: 4.0 s against 16.6 s, 165
#: against 183 us an interval)
HOT_FLAGS = ("-Og", "-shared", "-fPIC")
#: the other Functions' (module docstring)
PLAIN_FLAGS = ("-O0", "-shared", "-fPIC")
#: how long a run waits for another process compiling the same entry [s]
LOCK_TIMEOUT = 900.0


def mode() -> Mode:
    """The compile mode of `FLAPOPT_COMPILE` (ValueError naming it if not a mode)."""
    value = os.environ.get(MODE_ENV, "auto").strip().lower() or "auto"
    if value not in ("auto", "on", "off"):
        raise ValueError(f"{MODE_ENV}: expected auto, on or off, got {value!r}")
    return value  # type: ignore[return-value]


def cache_directory() -> Path:
    """Where the compiled libraries are kept."""
    base = os.environ.get(CACHE_ENV)
    if base:
        return Path(base).expanduser() / "compiled"
    cache = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(cache) / "flapopt" / "compiled"


def compiler() -> str | None:
    """The C compiler to use: `CC` or `cc` on the PATH (None if there is none)."""
    return shutil.which(os.environ.get("CC", "cc"))


def _note(message: str) -> None:
    from flapopt.publish import note

    note(message)


@dataclass(frozen=True)
class Entry:
    """One Function's place in the cache: its key, its library and its record."""

    function: ca.Function
    key: str
    directory: Path
    #: the library also exports the Function's Jacobian (`Function.jacobian`)
    with_jacobian: bool = False
    #: compiled with HOT_FLAGS (else PLAIN_FLAGS)
    hot: bool = True

    @property
    def flags(self) -> tuple[str, ...]:
        return HOT_FLAGS if self.hot else PLAIN_FLAGS

    @property
    def cost(self) -> float:
        """An estimate of the compile time, to start the longest first: the Function's
        instructions, four times as many with its Jacobian, a third at -O0."""
        return self.function.n_instructions() * (4 if self.with_jacobian else 1) \
            * (1 if self.hot else 1 / 3)

    @property
    def symbol(self) -> str:
        return f"{self.function.name()}_{self.key[:16]}"

    @property
    def library(self) -> Path:
        return self.directory / f"{self.symbol}.so"

    @property
    def record(self) -> Path:
        return self.directory / f"{self.symbol}.json"

    @property
    def lock(self) -> Path:
        return self.directory / f"{self.symbol}.lock"

    def load(self) -> ca.Function | None:
        """The compiled Function if the entry is whole (its library matches its record
        and loads), else None."""
        try:
            record = json.loads(self.record.read_text())
            digest = hashlib.sha256(self.library.read_bytes()).hexdigest()
        except (OSError, ValueError):
            return None
        if record.get("sha256") != digest or record.get("key") != self.key:
            return None
        try:
            return ca.external(self.symbol, str(self.library))
        except RuntimeError:
            return None

    def exists(self) -> bool:
        return self.record.is_file()

    def build(self, cc: str) -> ca.Function:
        """Compile the entry (under its lock; another process's finished build is taken
        as it is) and load it. RuntimeError if the compiler fails."""
        self.directory.mkdir(parents=True, exist_ok=True)
        with filelock.FileLock(str(self.lock), timeout=LOCK_TIMEOUT):
            loaded = self.load()
            if loaded is not None:
                return loaded
            with tempfile.TemporaryDirectory(dir=self.directory) as work:
                work_path = Path(work)
                renamed = _renamed(self.function, self.symbol)
                source = f"{self.symbol}.c"
                generator = ca.CodeGenerator(source, {"with_header": False})
                generator.add(renamed)
                if self.with_jacobian:
                    generator.add(renamed.jacobian())   # jac_<symbol>, found by external
                generator.generate(f"{work}/")
                built = work_path / f"{self.symbol}.so"
                result = subprocess.run([cc, *self.flags, source, "-o", built.name,
                                         "-lm"],
                                        cwd=work, capture_output=True, text=True)
                if result.returncode != 0 or not built.is_file():
                    raise RuntimeError(f"{cc} failed on {self.function.name()}: "
                                       f"{result.stderr.strip()[-300:]}")
                digest = hashlib.sha256(built.read_bytes()).hexdigest()
                os.replace(built, self.library)
                record = work_path / "record.json"
                record.write_text(json.dumps({"key": self.key, "sha256": digest,
                                              "function": self.function.name(),
                                              "jacobian": self.with_jacobian,
                                              "casadi": ca.__version__,
                                              "flags": list(self.flags)}))
                os.replace(record, self.record)
        loaded = self.load()
        if loaded is None:
            raise RuntimeError(f"{self.library} does not load after compiling it")
        return loaded


def _renamed(function: ca.Function, name: str) -> ca.Function:
    """The same SX Function under another name (the symbol its library exports)."""
    inputs = function.sx_in()
    return ca.Function(name, inputs, function.call(inputs), function.name_in(),
                       function.name_out())


def key_of(function: ca.Function, cc: str, with_jacobian: bool = False,
           identity: str | None = None, hot: bool = True) -> str:
    """The hash naming a Function's library: its graph, CasADi, the compiler, the flags
    (`hot`), whether the library has the Jacobian too. `identity`, when given, stands for
    the graph: a string that determines it (its name and what its builder derives it
    from), far cheaper than serialising a large derived graph."""
    digest = hashlib.sha256()
    graph = f"{function.name()}\n{identity}" if identity is not None \
        else function.serialize()
    flags = HOT_FLAGS if hot else PLAIN_FLAGS
    parts = [ca.__version__, _compiler_identity(cc), " ".join(flags), graph]
    if with_jacobian:     # (a Function alone keeps the key it had before this option)
        parts.insert(3, "with jacobian")
    for part in parts:
        data = part.encode()
        digest.update(len(data).to_bytes(8, "little"))
        digest.update(data)
    return digest.hexdigest()


_IDENTITIES: dict[str, str] = {}


def _compiler_identity(cc: str) -> str:
    if cc not in _IDENTITIES:
        try:
            version = subprocess.run([cc, "--version"], capture_output=True, text=True,
                                     timeout=30).stdout.splitlines()[:1]
        except (OSError, subprocess.SubprocessError):
            version = []
        _IDENTITIES[cc] = f"{cc} {' '.join(version)}"
    return _IDENTITIES[cc]


class Compilations:
    """The process's compilations: entries waiting, the costliest first (`Entry.cost`),
    each built by one of up to a thread a core; an entry already being built is not
    built twice. At the interpreter's exit (or after Ctrl-C) what still waits is not
    built — its futures fail — and only what is being built finishes."""

    def __init__(self) -> None:
        self._reset()
        os.register_at_fork(after_in_child=self._reset)
        # run before the interpreter joins its threads, as concurrent.futures' pools do
        threading._register_atexit(self._drain)  # type: ignore[attr-defined]

    def _reset(self) -> None:
        """Nothing waiting or building (also in a forked child: it has none of the
        parent's threads)."""
        self._lock = threading.Lock()
        self._waiting: list[tuple[float, int, Entry, str, Future]] = []
        self._building: dict[Path, Future] = {}
        self._order = itertools.count()
        self._threads = 0

    def submit(self, entries: Iterable[Entry], cc: str) -> list[Future]:
        """A future of each entry's loaded Function (RuntimeError, OSError or
        filelock.Timeout if it cannot be built)."""
        futures = []
        with self._lock:
            for entry in entries:
                future = self._building.get(entry.library)
                if future is None:
                    future = self._building[entry.library] = Future()
                    heapq.heappush(self._waiting,
                                   (-entry.cost, next(self._order), entry, cc, future))
                futures.append(future)
            for _ in range(min(workers() - self._threads, len(self._waiting))):
                try:
                    threading.Thread(target=self._work, name="flapopt-compile").start()
                except RuntimeError:    # no more threads: those running take the rest
                    break
                self._threads += 1
            unserved = self._take_waiting() if self._threads == 0 else []
        _fail(unserved, "could not start a compile thread")
        return futures

    def _work(self) -> None:
        while self._build_next():
            pass

    def _build_next(self) -> bool:
        """Build the costliest waiting entry (False if none waits: the thread ends). The
        entry stops being `building` before its waiters wake (a Compiler made after
        them builds a damaged entry again), and the thread keeps no reference to what
        it built."""
        with self._lock:
            if not self._waiting:
                self._threads -= 1
                return False
            _, _, entry, cc, future = heapq.heappop(self._waiting)
        try:
            built = entry.build(cc)
        except BaseException as error:   # handed to whoever waits for it
            self._done(entry)
            future.set_exception(error)
        else:
            self._done(entry)
            future.set_result(built)
        return True

    def _done(self, entry: Entry) -> None:
        with self._lock:
            del self._building[entry.library]

    def _take_waiting(self) -> list[Future]:
        """Remove what waits (the lock held) and return its futures."""
        waiting, self._waiting = self._waiting, []
        for _, _, entry, _, _ in waiting:
            del self._building[entry.library]
        return [future for *_, future in waiting]

    def _drain(self) -> None:
        with self._lock:
            unserved = self._take_waiting()
        _fail(unserved, "the process is exiting")


def _fail(futures: list[Future], reason: str) -> None:
    for future in futures:
        future.set_exception(RuntimeError(reason))


def workers() -> int:
    """Compiler processes at once: one a core this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:   # pragma: no cover - not Linux
        return os.cpu_count() or 1


COMPILATIONS = Compilations()


@dataclass
class Compiler:
    """Compiled copies of a set of SX Functions by name, as the mode allows: `ready()`
    returns those whose libraries exist (`on`: all of them, waiting for those still
    compiling unless told not to; `auto`: those in the cache, the others handed to a
    background process once a process; `off`: none). `notes` says what happened. The
    Functions named in `with_jacobian` are compiled with their Jacobians, those in
    `plain` with -O0 (module docstring); those named in `identities` are keyed by the
    identity given (`key_of`), the others by their serialised graph."""

    functions: dict[str, ca.Function]
    with_jacobian: frozenset[str] = frozenset()
    identities: dict[str, str] = field(default_factory=dict)
    plain: frozenset[str] = frozenset()
    mode: Mode = field(default_factory=mode)
    directory: Path = field(default_factory=cache_directory)
    notes: list[str] = field(default_factory=list)
    _entries: dict[str, Entry] = field(default_factory=dict)
    _loaded: dict[str, ca.Function] = field(default_factory=dict)
    _compiling: dict[str, Future] = field(default_factory=dict)
    _pid: int = 0     # the process that submitted _compiling
    _background: subprocess.Popen | None = None
    _cc: str | None = None

    def __post_init__(self) -> None:
        if self.mode == "off" or not self.functions:
            return
        self._cc = compiler()
        if self._cc is None:
            self._say("no C compiler found (cc or $CC): the kernels run on CasADi's "
                      "virtual machine")
            return
        self._entries = {}
        for name, function in self.functions.items():
            jacobian, hot = name in self.with_jacobian, name not in self.plain
            key = key_of(function, self._cc, jacobian, self.identities.get(name), hot)
            self._entries[name] = Entry(function, key, self.directory, jacobian, hot)
        self._load_cached()
        missing = [name for name in self._entries if name not in self._loaded]
        if missing and self.mode == "on":
            self._submit(missing)
        elif missing:
            self._start_background(missing)

    def _submit(self, names: list[str]) -> None:
        assert self._cc is not None   # no compiler: nothing is compiled
        futures = COMPILATIONS.submit((self._entries[name] for name in names), self._cc)
        self._compiling = dict(zip(names, futures, strict=True))
        self._pid = os.getpid()

    @property
    def compiling(self) -> bool:
        """Whether some of these Functions are being compiled for this run (`on`)."""
        return bool(self._compiling)

    def ready(self, wait: bool = True) -> dict[str, ca.Function]:
        """The compiled Functions available now (every one, or none: a partial set would
        gain little and cost a rebuild of the graph each time); with `wait`, once those
        compiling for this run are done."""
        if self._compiling and self._pid != os.getpid():
            self._submit(list(self._compiling))   # forked: the parent's threads are not here
        for name, future in list(self._compiling.items()):
            if wait or future.done():
                try:
                    self._loaded[name] = future.result()
                except (RuntimeError, OSError, filelock.Timeout) as error:
                    self._say(f"could not compile {name} ({error}); it runs on CasADi's "
                              "virtual machine")
                del self._compiling[name]     # (kept if the wait is interrupted)
        if self._entries and len(self._loaded) < len(self._entries):
            self._load_cached()
        return dict(self._loaded) if len(self._loaded) == len(self._entries) \
            and self._entries else {}

    def _load_cached(self) -> None:
        """Load every whole entry; a damaged one (its library not matching its record, or
        not loading) is said and left to be rebuilt."""
        for name, entry in self._entries.items():
            if name not in self._loaded and name not in self._compiling and entry.exists():
                loaded = entry.load()
                if loaded is not None:
                    self._loaded[name] = loaded
                elif self._background is None:
                    self._say(f"compiled kernel {entry.library.name} is damaged; "
                              "rebuilding it")

    def _start_background(self, names: list[str]) -> None:
        """Hand the named Functions to `python -m flapopt.compiled`, which waits for this
        process to exit and compiles them at nice 19."""
        names = [name for name in names if self._entries[name].symbol not in _HANDED_OVER]
        if not names:
            return      # this process has already handed them over
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            jobs = []
            for name in names:
                entry = self._entries[name]
                job = self.directory / f"{entry.symbol}.job"
                if not job.exists():
                    with tempfile.NamedTemporaryFile("w", dir=self.directory, delete=False,
                                                     suffix=".tmp") as handle:
                        json.dump({"key": entry.key, "jacobian": entry.with_jacobian,
                                   "hot": entry.hot,
                                   "function": entry.function.serialize()}, handle)
                    os.replace(handle.name, job)
                jobs.append(str(job))
            self._background = subprocess.Popen(
                ["nice", "-n", "19", sys.executable, "-m", "flapopt.compiled",
                 str(os.getpid()), *jobs],
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL, start_new_session=True,
                env={**os.environ, MODE_ENV: "on"})
        except OSError as error:
            self._say(f"could not start compiling the kernels ({error}); they run on "
                      "CasADi's virtual machine")
            return
        _HANDED_OVER.update(self._entries[name].symbol for name in names)
        count = "1 kernel runs" if len(names) == 1 else f"{len(names)} kernels run"
        self._say(f"{count} on CasADi's virtual machine; compiled for the next runs once "
                  "this one ends (FLAPOPT_COMPILE=on compiles now)")

    def _say(self, message: str) -> None:
        self.notes.append(message)
        _note(message)


#: the entries this process has handed to a background compiler
_HANDED_OVER: set[str] = set()


def _wait_for_exit(pid: int, poll: float = 0.5) -> None:
    """Return once the process `pid` has exited."""
    while True:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        except PermissionError:
            pass      # it exists, another user's: wait
        time.sleep(poll)


def _compile_jobs(paths: list[str]) -> int:
    """The background process: compile the jobs (each a serialised Function and its key,
    in the cache folder) into their entries, in parallel, then remove them."""
    cc = compiler()
    if cc is None:
        return 1
    jobs: list[tuple[Path, Entry]] = []
    for path in paths:
        job = Path(path)
        try:
            spec = json.loads(job.read_text())
            function = ca.Function.deserialize(spec["function"])
        except (OSError, ValueError, KeyError, RuntimeError):
            continue   # another process took it
        jobs.append((job, Entry(function, spec["key"], job.parent, bool(spec.get("jacobian")),
                                bool(spec.get("hot", True)))))
    futures = COMPILATIONS.submit((entry for _, entry in jobs), cc)
    failed = 0
    for (job, _), future in zip(jobs, futures, strict=True):
        try:
            future.result()
        except (RuntimeError, OSError, filelock.Timeout):
            failed += 1
        job.unlink(missing_ok=True)
    return 1 if failed else 0


if __name__ == "__main__":  # pragma: no cover - the background compiler's entry
    _wait_for_exit(int(sys.argv[1]))
    sys.exit(_compile_jobs(sys.argv[2:]))
