"""Built device models kept between runs, in the user's cache folder.

Deriving a model (energies -> Lagrange's equations, the wing's quadratures) runs at
Python speed: 0.2-0.25 s per LF1203 model, and a study builds one to three. Reading its
serialised Functions back takes 15-20 ms. An entry holds the Functions one build made,
with a little metadata, under a key that hashes

  flapopt's own source files (every edit changes it, which a version string would not),
  the device kind's module, the device's structure (its config with the parameter values
  blanked), the model options, the CasADi version and the entry format.

An entry is written to a temporary file and renamed into place while its lock
(`filelock`) is held, so concurrent runs and Dask workers never see half an entry. An
entry that cannot be read back whole (truncated, edited, another CasADi version) is never
trusted: it is rebuilt and replaced, with a note. A cache folder that cannot be written
is a note, never an error.

The folder is `FLAPOPT_CACHE_DIR` when set (`off` turns the cache off), else the platform's
user cache folder (`~/.cache/flapopt/builds` on Linux). Entries least recently used are
removed when the folder holds more than `FLAPOPT_CACHE_MAX_MB` (default 2000) megabytes;
`flapopt cache` shows the folder and clears it (only the files flapopt wrote).

What is not kept, measured (`benchmarks/build_cache.py`): the collocation equations and
the design NLP's derivatives are SX graphs that CasADi builds by its own (C++) automatic
differentiation, and it reads a serialised SX graph back at about the speed it builds
one — the LF1203 orbit residual and Jacobian (40 x degree 4): 0.17 s to build, 0.15 s to
read back 12.6 MB, and 0.2 s more to write them on the first run; the SUEX study's
Lagrangian Hessian (0.49 M nodes): 0.51 s to build, 0.52 s to read back 43 MB. Entries
for them would cost disk and first runs, and save nothing.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import filelock

ENTRY_FORMAT = 1
ENTRY_SUFFIX = ".casadi-entry"
LOCK_SUFFIX = ".lock"
CACHE_ENV = "FLAPOPT_CACHE_DIR"
LIMIT_ENV = "FLAPOPT_CACHE_MAX_MB"
DEFAULT_LIMIT_MB = 2000.0
#: how long a run waits for another run building the same entry [s]
LOCK_TIMEOUT = 600.0

Built = tuple[dict[str, ca.Function], dict]


class CorruptEntryError(Exception):
    """An entry that cannot be read back whole."""


@dataclass
class CacheStats:
    """What this process's cache did: entries read, built, rebuilt and unwritten."""

    hits: int = 0
    misses: int = 0
    rebuilt: int = 0
    unwritten: int = 0
    seconds_loading: float = 0.0
    seconds_building: float = 0.0


@dataclass
class FunctionCache:
    """A folder of cache entries (None: no cache, every fetch builds)."""

    directory: Path | None
    limit_bytes: float = DEFAULT_LIMIT_MB * 1e6
    stats: CacheStats = field(default_factory=CacheStats)
    _warned: bool = False

    def key(self, kind: str, parts: Iterable[str | bytes]) -> str:
        """The hex digest naming an entry of `kind` built from `parts`."""
        digest = hashlib.sha256()
        for part in (f"format {ENTRY_FORMAT}", f"casadi {ca.__version__}", kind, *parts):
            data = part.encode() if isinstance(part, str) else part
            digest.update(len(data).to_bytes(8, "little"))
            digest.update(data)
        return f"{kind}-{digest.hexdigest()[:40]}"

    def path(self, key: str) -> Path:
        assert self.directory is not None
        return self.directory / f"{key}{ENTRY_SUFFIX}"

    def fetch(self, kind: str, parts: Iterable[str | bytes], build: Callable[[], Built]
              ) -> Built:
        """The Functions and metadata of the entry for (kind, parts): read back if a whole
        entry is there, else built by `build()` and stored."""
        if self.directory is None:
            return build()
        key = self.key(kind, parts)
        path = self.path(key)
        clock = time.perf_counter()
        try:
            found = read_entry(path, key)
        except OSError:        # no entry (or a folder that cannot be read: build)
            found = None
        except CorruptEntryError as error:
            from flapopt.publish import note

            note(f"build cache: {path.name} unreadable ({error}); rebuilding it")
            self.stats.rebuilt += 1
            found = None
        if found is not None:
            self.stats.hits += 1
            self.stats.seconds_loading += time.perf_counter() - clock
            touch(path)
            return found
        self.stats.misses += 1
        clock = time.perf_counter()
        built = build()
        self.stats.seconds_building += time.perf_counter() - clock
        self._store(path, key, *built)
        return built

    def _store(self, path: Path, key: str, functions: Mapping[str, ca.Function],
               meta: dict) -> None:
        """Write the entry atomically under its lock; a folder that cannot be written is
        a note (once per process), not an error."""
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with filelock.FileLock(str(path) + LOCK_SUFFIX, timeout=LOCK_TIMEOUT):
                try:
                    read_entry(path, key)
                    return             # another run stored it meanwhile
                except (FileNotFoundError, CorruptEntryError):
                    pass
                write_entry(path, key, functions, meta)
            self.prune(keep=path)
        except (OSError, filelock.Timeout) as error:
            self.stats.unwritten += 1
            if not self._warned:
                from flapopt.publish import note

                note(f"build cache: cannot write to {path.parent} ({error}); "
                     "building without it")
                self._warned = True

    def entries(self) -> list[Path]:
        """The entry files in the folder."""
        if self.directory is None or not self.directory.is_dir():
            return []
        return sorted(self.directory.glob(f"*{ENTRY_SUFFIX}"))

    def size_bytes(self) -> int:
        return sum(entry.stat().st_size for entry in self.entries())

    def prune(self, keep: Path | None = None) -> list[Path]:
        """Remove the least recently used entries while the folder holds more than the
        limit (never `keep`, the entry just written); the removed paths."""
        entries = self.entries()
        sizes = {entry: entry.stat().st_size for entry in entries}
        total = sum(sizes.values())
        removed = []
        for entry in sorted(entries, key=lambda e: e.stat().st_mtime):
            if total <= self.limit_bytes:
                break
            if entry == keep:
                continue
            remove_entry(entry)
            total -= sizes[entry]
            removed.append(entry)
        return removed

    def clear(self) -> int:
        """Remove every entry (and its lock, and the temporary file of a write that was
        killed); the number of entries removed. Nothing else in the folder is touched."""
        entries = self.entries()
        for entry in entries:
            remove_entry(entry)
        if self.directory is not None and self.directory.is_dir():
            for unfinished in self.directory.glob(f".*{ENTRY_SUFFIX}.*.tmp"):
                unfinished.unlink(missing_ok=True)
        return len(entries)


def read_entry(path: Path, key: str) -> Built:
    """The Functions and metadata of an entry file; CorruptEntryError unless it is whole and
    written for this key by this CasADi version."""
    with open(path, "rb") as stream:
        header_line = stream.readline()
        payload = stream.read()
    try:
        header = json.loads(header_line)
    except ValueError as error:
        raise CorruptEntryError("no header") from error
    if not isinstance(header, dict) or header.get("key") != key \
            or header.get("format") != ENTRY_FORMAT or header.get("casadi") != ca.__version__:
        raise CorruptEntryError("written for another key, format or CasADi version")
    if hashlib.sha256(payload).hexdigest() != header.get("sha256"):
        raise CorruptEntryError("contents do not match their checksum")
    names = header.get("functions", [])
    try:
        unpacked = ca.StringDeserializer(payload.decode("ascii")).unpack()
    except Exception as error:   # CasADi raises RuntimeError with its own message
        raise CorruptEntryError(f"CasADi cannot read it back: {error}") from error
    functions = list(unpacked) if isinstance(unpacked, list | tuple) else [unpacked]
    if len(functions) != len(names):
        raise CorruptEntryError("holds another number of Functions than its header lists")
    return dict(zip(names, functions, strict=True)), header.get("meta", {})


def write_entry(path: Path, key: str, functions: Mapping[str, ca.Function], meta: dict
                ) -> None:
    """Write an entry file atomically: a temporary file in the same folder, renamed."""
    serializer = ca.StringSerializer()
    serializer.pack(list(functions.values()))
    payload = serializer.encode().encode("ascii")
    header = {"format": ENTRY_FORMAT, "casadi": ca.__version__, "key": key,
              "written_by": "flapopt", "functions": list(functions),
              "sha256": hashlib.sha256(payload).hexdigest(), "meta": meta}
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                         suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(json.dumps(header).encode() + b"\n")
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def touch(path: Path) -> None:
    """Mark an entry as used now (least recently used entries go first)."""
    with contextlib.suppress(OSError):
        os.utime(path)


def remove_entry(entry: Path) -> None:
    entry.unlink(missing_ok=True)
    Path(str(entry) + LOCK_SUFFIX).unlink(missing_ok=True)


def default_directory() -> Path:
    import platformdirs

    return Path(platformdirs.user_cache_dir("flapopt")) / "builds"


_CACHES: dict[tuple[str, str], FunctionCache] = {}


def function_cache() -> FunctionCache:
    """The cache the environment names (`FLAPOPT_CACHE_DIR`, `FLAPOPT_CACHE_MAX_MB`): one
    object per folder and limit in a process, so its statistics add up."""
    setting = os.environ.get(CACHE_ENV, "")
    limit = os.environ.get(LIMIT_ENV, "")
    if (setting, limit) not in _CACHES:
        directory = None if setting.strip().lower() == "off" else (
            Path(setting).expanduser() if setting else default_directory())
        try:
            limit_mb = float(limit) if limit else DEFAULT_LIMIT_MB
        except ValueError:
            limit_mb = DEFAULT_LIMIT_MB
        _CACHES[(setting, limit)] = FunctionCache(directory, limit_mb * 1e6)
    return _CACHES[(setting, limit)]


_SOURCE_DIGEST: str | None = None


def source_digest() -> str:
    """A hash of every Python source file of the flapopt package (its path and bytes):
    a model entry is only good for the code that built it."""
    global _SOURCE_DIGEST
    if _SOURCE_DIGEST is None:
        root = Path(__file__).resolve().parent
        digest = hashlib.sha256()
        for file in sorted(root.rglob("*.py")):
            digest.update(str(file.relative_to(root)).encode() + b"\0")
            digest.update(file.read_bytes())
        _SOURCE_DIGEST = digest.hexdigest()
    return _SOURCE_DIGEST


def file_digest(path: str | os.PathLike | None) -> str:
    """A hash of one file's bytes ('' when there is none)."""
    if path is None or not Path(path).is_file():
        return ""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
