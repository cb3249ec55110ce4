"""Checkpoints of long studies: every finished point of a sweep or sampling study is
written at once to an SQLite store beside its result folder (`.<name>.checkpoint`), so a
run stopped at any instant — Ctrl-C, SIGTERM, SIGKILL, a power cut — loses at most the
points in flight, and `flapopt run STUDY --resume` computes only what is missing.

The store records what it belongs to: the hash of the resolved study and the hash of
flapopt's own source code (every module of the package and of its problem kinds,
`flapopt.problems`, wherever that is installed), so a resume after the study or the code
changed is refused instead of mixing results. Each point is one row, committed on its own
(SQLite's journal makes a row either fully there or absent): its record (coordinates,
outputs, sensitivities, status, timing) and the solution that warm-starts its chunk's next
point, so a resumed chunk continues exactly where it stopped. Rows are tagged with the run
that computed them.

Rows are JSON, never pickle: reading a store found beside the results cannot execute
code. Numbers are JSON numbers (NaN and infinities as Python's json writes them), NumPy
arrays `{"__ndarray__": {"dtype", "shape", "base64"}}` (the raw little- or big-endian
bytes of a numeric dtype, as NumPy names it), tuples become lists; nothing else is
stored. A store that cannot be read back whole — a damaged page, a bad record — makes
`--resume` refuse with one message; a run without `--resume` discards it and starts
afresh.

One run at a time owns a destination's store: `open_checkpoint` takes its lock
(`.<name>.checkpoint.lock`, a `filelock`) at once or refuses — naming the run that holds
it — and the lock is kept until the run ends (`claims`), past publishing and removing the
store, so that a second run into the same destination can neither discard nor remove a
live store. A store that is a symbolic link, or that is read-only (no write permission
for its owner, so also under root), is refused, never written through."""

from __future__ import annotations

import base64
import contextlib
import hashlib
import importlib.util
import json
import sqlite3
import stat
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import filelock
import numpy as np

import flapopt
from flapopt import publish
from flapopt.optimize.sweep import PointOutcome, PointRecord
from flapopt.schema import ConfigError

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points (
    idx INTEGER PRIMARY KEY, ok INTEGER NOT NULL, run INTEGER NOT NULL,
    record TEXT NOT NULL, warm TEXT);
"""
#: how records are stored (a store of another format is never resumed)
FORMAT = "json-1"
#: the files SQLite may keep beside a store
_JOURNALS = ("-journal", "-wal", "-shm")
#: the marker of an encoded NumPy array
_ARRAY = "__ndarray__"

#: stores whose lock this process holds, until the end of `claims()` (or of the process)
_claimed: dict[Path, filelock.BaseFileLock] = {}


class CheckpointError(ConfigError):
    """A checkpoint that cannot be used as it is; the message says what to do."""


def code_roots() -> list[Path]:
    """The folders of flapopt's source: the package and its problem kinds
    (`flapopt.problems`, the top-level folder problems/ in a source checkout), the
    latter left out when it lies inside the former."""
    package = Path(flapopt.__file__).resolve().parent
    roots = [package]
    spec = importlib.util.find_spec("flapopt.problems")
    for location in (spec.submodule_search_locations or []) if spec else []:
        folder = Path(location).resolve()
        if folder != package and package not in folder.parents:
            roots.append(folder)
    return roots


def source_hash(roots: list[Path] | None = None) -> str:
    """SHA-256 of flapopt's source: every .py file under `roots` (default:
    `code_roots()`), by root and relative path."""
    digest = hashlib.sha256()
    for number, root in enumerate(roots if roots is not None else code_roots()):
        for path in sorted(root.rglob("*.py")):
            digest.update(f"{number}:{path.relative_to(root)}\0".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def encode(value: Any) -> Any:
    """A value as plain JSON data (see the module text); TypeError for anything else."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "biufc":
            raise TypeError(f"a checkpoint stores numeric arrays only, not {value.dtype}")
        return {_ARRAY: {"dtype": value.dtype.str, "shape": list(value.shape),
                         "base64": base64.b64encode(value.tobytes(order="C")).decode("ascii")}}
    if isinstance(value, np.generic):
        return encode(value.item())
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value) or _ARRAY in value:
            raise TypeError("a checkpoint stores mappings with text keys only")
        return {k: encode(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [encode(v) for v in value]
    if value is None or isinstance(value, bool | int | float | str):
        return value
    raise TypeError(f"a checkpoint cannot store a {type(value).__name__}")


def decode(data: Any) -> Any:
    """The value `encode` made of it; ValueError if it is not such data."""
    if isinstance(data, dict):
        if _ARRAY in data:
            return _array(data)
        return {k: decode(v) for k, v in data.items()}
    if isinstance(data, list):
        return [decode(v) for v in data]
    return data


def _array(data: dict) -> np.ndarray:
    spec = data[_ARRAY]
    if len(data) != 1 or not isinstance(spec, dict) or set(spec) != {"dtype", "shape",
                                                                      "base64"}:
        raise ValueError("a malformed array")
    dtype = np.dtype(str(spec["dtype"]))
    shape = spec["shape"]
    if dtype.kind not in "biufc" or not isinstance(shape, list) or not all(
            isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in shape):
        raise ValueError("a malformed array")
    raw = base64.b64decode(str(spec["base64"]), validate=True)
    if len(raw) != dtype.itemsize * int(np.prod(shape, dtype=np.int64)):
        raise ValueError("an array whose data does not match its shape")
    return np.frombuffer(raw, dtype=dtype).reshape(shape).copy()


def record_text(record: PointRecord) -> str:
    """A point's record (without its warm solution) as JSON text."""
    outcome = record.outcome
    return json.dumps(encode({
        "index": record.index, "coords": record.coords, "start": record.start,
        "seconds": record.seconds,
        "outcome": {"ok": outcome.ok, "status": outcome.status, "outputs": outcome.outputs,
                    "sensitivities": outcome.sensitivities, "flags": outcome.flags,
                    "details": outcome.details}}))


def record_from(text: str) -> PointRecord:
    """The record `record_text` wrote; ValueError (or KeyError/TypeError) if it is not
    one."""
    data = decode(json.loads(text))
    outcome = data["outcome"]
    fields = {"index": (int,), "coords": (dict,), "start": (str,), "seconds": (int, float)}
    parts = {"ok": (bool,), "status": (str,), "outputs": (dict,), "sensitivities": (dict,),
             "flags": (list,), "details": (dict,)}
    for source, wanted in ((data, fields), (outcome, parts)):
        for name, kinds in wanted.items():
            value = source[name]
            if not isinstance(value, kinds) or bool not in kinds and isinstance(value, bool):
                raise ValueError(f"{name}: expected a {kinds[-1].__name__}")
    return PointRecord(data["index"], data["coords"], PointOutcome(
        outcome["ok"], outcome["status"], outcome["outputs"], outcome["sensitivities"],
        outcome["flags"], outcome["details"]), data["start"], float(data["seconds"]))


@dataclass
class Checkpoint:
    """An open checkpoint store; `run` numbers this run (1 for a fresh store);
    `finished` the points read back from it when resumed."""

    path: Path
    connection: sqlite3.Connection
    run: int
    finished: dict[int, tuple[PointRecord, Any]] = field(default_factory=dict)

    def done(self, retry_failed: bool = False) -> dict[int, tuple[PointRecord, Any]]:
        """Finished points: index -> (record, warm solution); failed ones left out when
        they are to be retried."""
        return {k: (record, warm) for k, (record, warm) in self.finished.items()
                if record.outcome.ok or not retry_failed}

    def add(self, record: PointRecord, warm: Any) -> None:
        """One finished point, committed at once."""
        row = (record.index, int(record.outcome.ok), self.run, record_text(record),
               None if warm is None else json.dumps(encode(warm)))
        try:
            self.connection.execute("INSERT OR REPLACE INTO points (idx, ok, run, record, "
                                    "warm) VALUES (?, ?, ?, ?, ?)", row)
            self.connection.commit()
        except sqlite3.Error as err:
            raise CheckpointError(f"{self.path}: the checkpoint cannot be written any more "
                                  f"({err}); nothing was published") from None

    def counts_by_run(self) -> dict[int, int]:
        return dict(self.connection.execute("SELECT run, COUNT(*) FROM points GROUP BY run"))

    def close(self) -> None:
        self.connection.close()


@contextlib.contextmanager
def claims() -> Iterator[None]:
    """The checkpoint locks taken during a run, released when it ends (after its
    store was published and removed)."""
    try:
        yield
    finally:
        while _claimed:
            _claimed.popitem()[1].release()


def _claim(path: Path) -> None:
    """Take the lock of the store at `path` for this run, at once, or refuse."""
    if path in _claimed:
        return
    try:
        _claimed[path] = publish.take_lock(_lock_of(path), 0, _writing(path))
    except publish.OutputError as err:
        raise CheckpointError(str(err)) from None


def open_checkpoint(path: Path, study_hash: str, resume: bool, points: int | None = None
                    ) -> tuple[Checkpoint, str]:
    """The checkpoint at `path` for a study of `points` points: resumed (after checking
    that study and code match and reading every finished point back) or started afresh
    (an old store of flapopt's is discarded). Returns it and a line saying what happened.
    CheckpointError names --resume when the store belongs to something else or cannot be
    read, and the store when another run holds it or it cannot be written. Every refusal
    comes before anything is written (the store is read, and its lock only tried, until
    it is known to be usable)."""
    _refuse_links(path)
    exists = path.exists()
    if exists and stat.S_IMODE(path.stat().st_mode) & stat.S_IWUSR == 0:
        raise CheckpointError(f"{path}: the checkpoint is read-only; flapopt neither "
                              "resumes into it nor replaces it: make it writable (chmod "
                              "u+w) or move it away")
    # a live run's store is asked about before it is read: mid-transaction (or stopped
    # there) it may not be readable by another connection, and the run is the reason
    holder = publish.lock_holder(_lock_of(path))
    if holder is not None and path not in _claimed:
        raise CheckpointError(f"another flapopt run ({holder}) is {_writing(path)}; run "
                              "again when it has finished, or choose another --out")
    if exists and not _written_by_flapopt(path):
        raise CheckpointError(f"{path}: exists and is not a readable flapopt checkpoint; "
                              "move it away (flapopt keeps the checkpoint of a study there)")
    finished = seen = None
    if exists and resume and not Path(f"{path}-journal").exists():
        # checked read-only first (a journal left by a killed run is rolled back by a
        # writing connection only: such a store is checked once it is claimed)
        seen = _signature(path)
        finished = _verified(_connect(path, read_only=True), path, study_hash, points)
    _claim(path)
    message = ""
    exists = path.exists()     # as it is now that no other run can change it
    if not exists:
        finished = None
    if exists and not resume:
        _discard(path)
        message = f"discarded the checkpoint of an earlier run ({path}); use --resume to " \
                  "continue one"
    elif not exists and resume:
        message = f"nothing to resume ({path} does not exist): running from the start"
    connection = _connect(path, read_only=False)
    try:
        if exists and resume and _signature(path) != seen:   # changed before the claim
            finished = _verified(connection, path, study_hash, points, close=False)
        checkpoint = _prepared(connection, path, study_hash, finished)
    except BaseException:
        connection.close()
        raise
    if finished is not None:
        message = f"resuming from {path}: {len(finished)} points already done"
    return checkpoint, message


def _lock_of(path: Path) -> Path:
    return path.with_name(f"{path.name}.lock")


def _writing(path: Path) -> str:
    """What the run that holds a store's lock is doing, naming its destination (the
    store of `D` is `.D.checkpoint`, `publish.Destination.checkpoint`)."""
    name = path.name.removeprefix(".").removesuffix(".checkpoint")
    return f"writing {path.with_name(name)} (its checkpoint {path.name} is locked)"


def _signature(path: Path) -> tuple[int, int, int]:
    info = path.stat()
    return info.st_ino, info.st_mtime_ns, info.st_size


def _connect(path: Path, read_only: bool) -> sqlite3.Connection:
    try:
        if read_only:
            return sqlite3.connect(f"{path.absolute().as_uri()}?mode=ro", uri=True,
                                   timeout=5.0)
        return sqlite3.connect(path, timeout=5.0)
    except sqlite3.Error as err:
        raise CheckpointError(f"{path}: the checkpoint cannot be opened ({err})") from None


def _verified(connection: sqlite3.Connection, path: Path, study_hash: str,
              points: int | None, close: bool = True) -> dict[int, tuple[PointRecord, Any]]:
    """Every finished point of a store to resume, after checking its pages and that it
    belongs to this study, this code and this format."""
    try:
        try:
            meta = dict(connection.execute("SELECT key, value FROM meta"))
        except sqlite3.DatabaseError as err:
            raise _damaged(path, err) from None
        _check_pages(connection, path)
        for key, value, what in (("format", FORMAT, "it was written by another version "
                                  "of flapopt"),
                                 ("study", study_hash, "the study (or its device) changed"),
                                 ("code", source_hash(), "flapopt's code changed")):
            if meta.get(key) != value:
                raise CheckpointError(f"--resume: {what} since the checkpoint {path} was "
                                      "written; run without --resume to start afresh")
        return _read_back(connection, path, points)
    finally:
        if close:
            connection.close()


def _prepared(connection: sqlite3.Connection, path: Path, study_hash: str,
              finished: dict[int, tuple[PointRecord, Any]] | None) -> Checkpoint:
    """The store ready for this run: its tables made (a fresh one) or its finished
    points (a resumed one), and this run numbered."""
    try:
        connection.executescript(SCHEMA)
        meta = dict(connection.execute("SELECT key, value FROM meta"))
        if not meta:
            connection.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                                   [("format", FORMAT), ("study", study_hash),
                                    ("code", source_hash()), ("written_by", "flapopt")])
        run = int(meta.get("runs", "0")) + 1
        connection.execute("INSERT OR REPLACE INTO meta (key, value) VALUES ('runs', ?)",
                           (str(run),))
        connection.commit()
    except (sqlite3.Error, ValueError) as err:
        raise CheckpointError(f"{path}: the checkpoint cannot be written ({err})") from None
    return Checkpoint(path, connection, run, finished or {})


def _read_back(connection: sqlite3.Connection, path: Path, points: int | None
               ) -> dict[int, tuple[PointRecord, Any]]:
    """Every point of a store, checked (the database pages and each record)."""
    finished = {}
    try:
        for idx, ok, record, warm in connection.execute(
                "SELECT idx, ok, record, warm FROM points"):
            where = f"the record of point {idx}"
            try:
                point = record_from(record)
                solution = None if warm is None else decode(json.loads(warm))
            except (ValueError, KeyError, TypeError, AttributeError) as err:
                raise _damaged(path, f"{where}: {str(err)[:80]}") from None
            if point.index != idx or point.outcome.ok != bool(ok) or (
                    points is not None and not 0 <= idx < points):
                raise _damaged(path, f"{where} does not belong to this study's points")
            finished[idx] = (point, solution)
    except sqlite3.DatabaseError as err:
        raise _damaged(path, err) from None
    return finished


def _check_pages(connection: sqlite3.Connection, path: Path) -> None:
    """Refuse a store whose database pages are damaged (SQLite's quick_check)."""
    try:
        check = connection.execute("PRAGMA quick_check").fetchall()
    except sqlite3.DatabaseError as err:
        raise _damaged(path, err) from None
    if check != [("ok",)]:
        raise _damaged(path, check[0][0])


def _damaged(path: Path, reason: object) -> CheckpointError:
    shown = " ".join(str(reason).replace("*", "").split())   # SQLite's lines, one line
    shown = shown if len(shown) <= 100 else shown[:100] + "..."
    return CheckpointError(f"--resume: the checkpoint {path} is damaged ({shown}); run "
                           "without --resume to discard it and start afresh")


def _refuse_links(path: Path) -> None:
    for name in (path, *(Path(f"{path}{suffix}") for suffix in _JOURNALS)):
        if name.is_symlink():
            raise CheckpointError(f"{name}: a symbolic link where flapopt keeps a "
                                  "checkpoint; flapopt does not write through links: "
                                  "remove it")


def _written_by_flapopt(path: Path) -> bool:
    try:
        connection = sqlite3.connect(f"{path.absolute().as_uri()}?mode=ro", uri=True)
        try:
            row = connection.execute("SELECT value FROM meta WHERE key = 'written_by'"
                                     ).fetchone()
        finally:
            connection.close()
    except sqlite3.Error:
        return False
    return row is not None and row[0] == "flapopt"


def remove_checkpoint(path: Path) -> None:
    """Delete a checkpoint store (once its study is published); anything there that
    flapopt did not write is left alone."""
    if not path.is_symlink() and path.exists() and _written_by_flapopt(path):
        _discard(path)


def _discard(path: Path) -> None:
    for suffix in ("", *_JOURNALS):
        name = Path(f"{path}{suffix}")
        if not name.is_symlink():
            name.unlink(missing_ok=True)
