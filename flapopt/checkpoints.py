"""Checkpoints of long studies: every finished point of a sweep or sampling study is
written at once to an SQLite store beside its result folder (`.<name>.checkpoint`), so a
run stopped at any instant — Ctrl-C, SIGTERM, SIGKILL, a power cut — loses at most the
points in flight, and `flapopt run STUDY --resume` computes only what is missing.

The store records what it belongs to: the hash of the resolved study and the hash of
flapopt's own source code (every module of the package), so a resume after the study or
the code changed is refused instead of mixing results. Each point is one row, committed
on its own (SQLite's journal makes a row either fully there or absent): its record
(coordinates, outputs, sensitivities, status, timing) and the solution that warm-starts
its chunk's next point, so a resumed chunk continues exactly where it stopped. Rows are
tagged with the run that computed them."""

from __future__ import annotations

import hashlib
import pickle
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import flapopt
from flapopt.schema import ConfigError

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points (
    idx INTEGER PRIMARY KEY, ok INTEGER NOT NULL, run INTEGER NOT NULL,
    record BLOB NOT NULL, warm BLOB);
"""


def source_hash() -> str:
    """SHA-256 of flapopt's source: every .py file of the installed package, by path."""
    digest = hashlib.sha256()
    root = Path(flapopt.__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


@dataclass
class Checkpoint:
    """An open checkpoint store; `run` numbers this run (1 for a fresh store)."""

    path: Path
    connection: sqlite3.Connection
    run: int

    def done(self, retry_failed: bool = False) -> dict[int, tuple[Any, Any]]:
        """Finished points: index -> (record, warm solution); failed ones left out when
        they are to be retried."""
        rows = self.connection.execute("SELECT idx, ok, record, warm FROM points")
        return {idx: (pickle.loads(record), None if warm is None else pickle.loads(warm))
                for idx, ok, record, warm in rows if ok or not retry_failed}

    def add(self, record: Any, warm: Any) -> None:
        """One finished point, committed at once."""
        self.connection.execute(
            "INSERT OR REPLACE INTO points (idx, ok, run, record, warm) VALUES (?, ?, ?, ?, ?)",
            (record.index, int(record.outcome.ok), self.run, pickle.dumps(record),
             None if warm is None else pickle.dumps(warm)))
        self.connection.commit()

    def counts_by_run(self) -> dict[int, int]:
        return dict(self.connection.execute("SELECT run, COUNT(*) FROM points GROUP BY run"))

    def close(self) -> None:
        self.connection.close()



def open_checkpoint(path: Path, study_hash: str, resume: bool) -> tuple[Checkpoint, str]:
    """The checkpoint at `path` for a study: resumed (after checking that study and code
    match) or started afresh (an old store is discarded). Returns it and a line saying
    what happened. ConfigError names --resume when the store belongs to something else."""
    code = source_hash()
    message = ""
    if path.exists() and not _written_by_flapopt(path):
        raise ConfigError(f"{path}: exists and is not a flapopt checkpoint; move it away "
                          "(flapopt keeps the checkpoint of a study there)")
    if path.exists() and not resume:
        _discard(path)
        message = f"discarded the checkpoint of an earlier run ({path}); use --resume to " \
                  "continue one"
    elif not path.exists() and resume:
        message = f"nothing to resume ({path} does not exist): running from the start"
    connection = sqlite3.connect(path, timeout=30.0)
    connection.executescript(SCHEMA)
    meta = dict(connection.execute("SELECT key, value FROM meta"))
    if meta:
        for key, value, what in (("study", study_hash, "the study (or its device) changed"),
                                 ("code", code, "flapopt's code changed")):
            if meta.get(key) != value:
                connection.close()
                raise ConfigError(f"--resume: {what} since the checkpoint {path} was "
                                  "written; run without --resume to start afresh")
        run = int(meta.get("runs", "1")) + 1
        done = connection.execute("SELECT COUNT(*) FROM points").fetchone()[0]
        message = f"resuming from {path}: {done} points already done"
    else:
        run = 1
        connection.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                               [("study", study_hash), ("code", code),
                                ("written_by", "flapopt")])
    connection.execute("INSERT OR REPLACE INTO meta (key, value) VALUES ('runs', ?)",
                       (str(run),))
    connection.commit()
    return Checkpoint(path, connection, run), message


def _written_by_flapopt(path: Path) -> bool:
    try:
        connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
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
    if path.exists() and _written_by_flapopt(path):
        _discard(path)


def _discard(path: Path) -> None:
    for suffix in ("", "-journal", "-wal", "-shm"):
        Path(f"{path}{suffix}").unlink(missing_ok=True)
