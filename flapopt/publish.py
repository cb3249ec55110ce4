"""Where results go, and the rules that keep a user's files safe.

flapopt only ever replaces a folder that it wrote itself. Every result folder carries a
manifest (`manifest.json`: written by flapopt, the study, the hash of its resolved config,
the versions, and the list of files). A destination is accepted when it

- does not exist yet (its nearest existing parent is a writable folder), or
- is an empty folder, or
- is a folder with a flapopt manifest and no file that the manifest does not list;

and refused (`OutputError`, before any computation) when it is a file, a symbolic link,
a folder holding anything else, the filesystem root, the current folder or one of its
parents, or an unwritable place.

Publishing is atomic and safe under concurrent runs. Each destination `D` has, next to
it, one lock (`.D.lock`, a `filelock`) and one staging folder (`.D.partial/`) guarded by
that lock: a run writes its files into the staging folder, writes the manifest, and swaps
the staging folder in place of `D` while it holds the lock. A staging folder found when
the lock is taken was left by a run that died (SIGKILL, power loss) and is discarded with
a message. A failed run leaves `D` untouched and writes its diagnostics into the sibling
folder `D.failed/` (also flapopt's, replaced on each failure).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import filelock

MANIFEST = "manifest.json"
STAGING_MARK = ".flapopt-staging"
WRITTEN_BY = "flapopt"
#: permissions of published folders and files (readable by others)
FOLDER_MODE = 0o755
FILE_MODE = 0o644


class OutputError(ValueError):
    """A destination that flapopt will not write to; the message says why."""


def read_manifest(folder: Path) -> dict | None:
    """The flapopt manifest of a folder, or None if it has none (or not one of ours)."""
    path = folder / MANIFEST
    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > 1_000_000:
            return None
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != WRITTEN_BY \
            or not isinstance(data.get("files"), list):
        return None
    return data


def _foreign_entries(folder: Path) -> list[str]:
    """Entries of a flapopt result folder that its manifest does not list."""
    manifest = read_manifest(folder)
    assert manifest is not None
    listed = {str(name) for name in manifest["files"]} | {MANIFEST}
    return sorted(entry.name for entry in folder.iterdir() if entry.name not in listed)


def _check_replaceable(path: Path, label: str) -> None:
    """Refuse unless `path` is absent, an empty folder, or a clean flapopt folder."""
    if path.is_symlink():
        raise OutputError(f"{label} {path} is a symbolic link; flapopt does not replace "
                          "links: give the folder itself or another path")
    if not path.exists():
        return
    if not path.is_dir():
        raise OutputError(f"{label} {path} is a file, not a folder; flapopt will not "
                          "replace it")
    try:
        entries = list(path.iterdir())
    except OSError as err:
        raise OutputError(f"{label} {path} cannot be read: {err.strerror}") from None
    if not entries:
        return
    if read_manifest(path) is None:
        raise OutputError(f"{label} {path} is a folder that flapopt did not write (it has "
                          f"no {MANIFEST}); flapopt will not replace it: choose an empty "
                          "or new folder")
    foreign = _foreign_entries(path)
    if foreign:
        shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise OutputError(f"{label} {path} holds files that flapopt did not write "
                          f"({shown}); move them away or choose another folder")


@dataclass(frozen=True)
class Destination:
    """A checked result folder and its siblings (lock, staging, failure folder)."""

    path: Path

    @property
    def lock_path(self) -> Path:
        return self.path.with_name(f".{self.path.name}.lock")

    @property
    def staging(self) -> Path:
        return self.path.with_name(f".{self.path.name}.partial")

    @property
    def retired(self) -> Path:
        return self.path.with_name(f".{self.path.name}.old")

    @property
    def failed(self) -> Path:
        return self.path.with_name(f"{self.path.name}.failed")

    @property
    def checkpoint(self) -> Path:
        """The checkpoint store of the study published here (`flapopt.checkpoints`)."""
        return self.path.with_name(f".{self.path.name}.checkpoint")

    def check(self) -> None:
        """Refuse (OutputError) a destination that flapopt must not or cannot write."""
        _check_replaceable(self.path, "output folder")
        _check_replaceable(self.failed, "failure folder")
        ancestor = self.path.parent
        while not ancestor.exists() and not ancestor.is_symlink():
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise OutputError(f"output folder {self.path}: {ancestor} is not a folder")
        if not os.access(ancestor, os.W_OK | os.X_OK):
            raise OutputError(f"output folder {self.path}: {ancestor} is not writable")

    def lock(self) -> filelock.BaseFileLock:
        """The lock guarding this destination's staging folder and its swap; creates the
        parent folders."""
        self.path.parent.mkdir(parents=True, exist_ok=True, mode=FOLDER_MODE)
        return filelock.FileLock(self.lock_path)


def destination(path: str | Path) -> Destination:
    """A checked Destination for a path given by the user (`--out`) or by a study name."""
    text = str(path)
    if not text.strip():
        raise OutputError("output folder: empty path")
    absolute = Path(os.path.abspath(text))
    if absolute.parent == absolute:
        raise OutputError(f"output folder {text}: the filesystem root cannot be a result "
                          "folder")
    here = Path(os.path.abspath(os.getcwd()))
    if absolute == here or absolute in here.parents:
        raise OutputError(f"output folder {text}: contains the current folder; choose a "
                          "folder inside it")
    target = Destination(absolute)
    target.check()
    return target


def note(message: str) -> None:
    print(f"note: {message}", file=sys.stderr, flush=True)


def recover(target: Destination) -> None:
    """With the lock held: clear what a run that died left (its staging folder; a result
    moved aside during a swap that did not finish)."""
    if target.staging.exists() or target.staging.is_symlink():
        if target.staging.is_symlink() or not (target.staging / STAGING_MARK).is_file():
            raise OutputError(f"{target.staging} exists and was not made by flapopt; "
                              "remove it to write to " + str(target.path))
        note(f"discarding the unfinished output of an earlier run ({target.staging})")
        shutil.rmtree(target.staging)
    if target.retired.is_dir() and read_manifest(target.retired) is not None:
        if target.path.exists():
            shutil.rmtree(target.retired)
        else:
            note(f"restoring {target.path} from an interrupted replacement")
            os.replace(target.retired, target.path)


def new_staging(target: Destination) -> Path:
    """The staging folder of a destination, empty and marked (lock held)."""
    target.staging.mkdir(mode=FOLDER_MODE)
    (target.staging / STAGING_MARK).write_text("flapopt staging folder\n")
    return target.staging


def seal(folder: Path, manifest: dict) -> None:
    """Write the manifest listing the folder's files and set published permissions."""
    (folder / STAGING_MARK).unlink(missing_ok=True)
    files = sorted(entry.name for entry in folder.iterdir() if entry.name != MANIFEST)
    (folder / MANIFEST).write_text(json.dumps({"written_by": WRITTEN_BY, **manifest,
                                               "files": files}, indent=2) + "\n")
    os.chmod(folder, FOLDER_MODE)
    for entry in folder.iterdir():
        os.chmod(entry, FILE_MODE)


def swap_in(staging: Path, path: Path, retired: Path) -> None:
    """Replace `path` (absent, empty or a checked flapopt folder) by `staging` (lock
    held)."""
    if path.exists():
        os.replace(path, retired)
    os.replace(staging, path)
    if retired.exists():
        shutil.rmtree(retired)
