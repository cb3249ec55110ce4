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
- `on`: compile what is not in the cache before using it (the run waits);
- `auto` (default): use what the cache holds; what it does not is compiled for the next
  runs by a background process that waits until this run has exited and then compiles
  at the lowest CPU priority (`nice 19`) — so a cold cache never makes a run slower than
  the virtual machine would. (Compiling while the run solved, even at nice 19, made the
  hover study's single solve 1.33x slower on this two-thread machine,
  benchmarks/compile_rule.py.) Libraries another process finishes while the run goes on
  are taken up before the next solve (`Compiler.ready`): the values are bitwise the
  same.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import casadi as ca
import filelock

Mode = Literal["auto", "on", "off"]
MODE_ENV = "FLAPOPT_COMPILE"
CACHE_ENV = "FLAPOPT_CACHE_DIR"
#: -Og: as fast as -O1 for these straight-line kernels at a third of its compile time
#: (hover's Hessian kernel: 4.0 s against 16.6 s, 165 against 183 us an interval)
FLAGS = ("-Og", "-shared", "-fPIC")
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
                result = subprocess.run([cc, *FLAGS, source, "-o", built.name, "-lm"],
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
                                              "flags": list(FLAGS)}))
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
           identity: str | None = None) -> str:
    """The hash naming a Function's library: its graph, CasADi, the compiler, the flags,
    whether the library has the Jacobian too. `identity`, when given, stands for the
    graph: a string that determines it (its name and what its builder derives it from),
    far cheaper than serialising a large derived graph."""
    digest = hashlib.sha256()
    graph = f"{function.name()}\n{identity}" if identity is not None \
        else function.serialize()
    parts = [ca.__version__, _compiler_identity(cc), " ".join(FLAGS), graph]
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


@dataclass
class Compiler:
    """Compiled copies of a set of SX Functions by name, as the mode allows: `ready()`
    returns those whose libraries exist (`on`: all of them, compiled now if need be;
    `auto`: those in the cache, the others handed to a background process once a
    process; `off`: none). `notes` says what happened. The Functions named in
    `with_jacobian` are compiled with their Jacobians; those named in `identities` are
    keyed by the identity given (`key_of`), the others by their serialised graph."""

    functions: dict[str, ca.Function]
    with_jacobian: frozenset[str] = frozenset()
    identities: dict[str, str] = field(default_factory=dict)
    mode: Mode = field(default_factory=mode)
    directory: Path = field(default_factory=cache_directory)
    notes: list[str] = field(default_factory=list)
    _entries: dict[str, Entry] = field(default_factory=dict)
    _loaded: dict[str, ca.Function] = field(default_factory=dict)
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
            jacobian = name in self.with_jacobian
            key = key_of(function, self._cc, jacobian, self.identities.get(name))
            self._entries[name] = Entry(function, key, self.directory, jacobian)
        self._load_cached()
        missing = [name for name in self._entries if name not in self._loaded]
        if missing and self.mode == "on":
            self._compile_now(missing)
        elif missing:
            self._start_background(missing)

    def ready(self) -> dict[str, ca.Function]:
        """The compiled Functions available now (every one, or none: a partial set would
        gain little and cost a rebuild of the graph each time)."""
        if self._entries and len(self._loaded) < len(self._entries):
            self._load_cached()
        return dict(self._loaded) if len(self._loaded) == len(self._entries) \
            and self._entries else {}

    def _load_cached(self) -> None:
        """Load every whole entry; a damaged one (its library not matching its record, or
        not loading) is said and left to be rebuilt."""
        for name, entry in self._entries.items():
            if name not in self._loaded and entry.exists():
                loaded = entry.load()
                if loaded is not None:
                    self._loaded[name] = loaded
                elif self._background is None:
                    self._say(f"compiled kernel {entry.library.name} is damaged; "
                              "rebuilding it")

    def _compile_now(self, names: Iterable[str]) -> None:
        """Compile the named entries in parallel threads (each a compiler process)."""
        from concurrent.futures import ThreadPoolExecutor

        assert self._cc is not None   # no compiler: nothing is compiled
        names = [name for name in names if name not in self._loaded]
        workers = max(1, min(len(names), os.cpu_count() or 1))
        with ThreadPoolExecutor(workers) as pool:
            futures = {name: pool.submit(self._entries[name].build, self._cc)
                       for name in names}
        for name, future in futures.items():
            try:
                self._loaded[name] = future.result()
            except (RuntimeError, OSError, filelock.Timeout) as error:
                self._say(f"could not compile {name} ({error}); it runs on CasADi's "
                          "virtual machine")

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
    """The background process: compile each job (a serialised Function and its key, in
    the cache folder) into its entry, then remove the job."""
    cc = compiler()
    if cc is None:
        return 1
    failed = 0
    for path in paths:
        job = Path(path)
        try:
            spec = json.loads(job.read_text())
            function = ca.Function.deserialize(spec["function"])
        except (OSError, ValueError, KeyError, RuntimeError):
            continue   # another process took it
        try:
            Entry(function, spec["key"], job.parent, bool(spec.get("jacobian"))).build(cc)
        except (RuntimeError, OSError, filelock.Timeout):
            failed += 1
        job.unlink(missing_ok=True)
    return 1 if failed else 0


if __name__ == "__main__":  # pragma: no cover - the background compiler's entry
    _wait_for_exit(int(sys.argv[1]))
    sys.exit(_compile_jobs(sys.argv[2:]))
