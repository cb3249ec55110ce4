"""What a run tells the person at the terminal while it works (progress lines go to
standard output, notes to standard error)."""

from __future__ import annotations

import sys


def say(message: str) -> None:
    """One progress line of a run, flushed at once."""
    print(f"  {message}", flush=True)


def note(message: str) -> None:
    """A note on standard error: something the user should know that is not an error."""
    print(f"note: {message}", file=sys.stderr, flush=True)


def _bar() -> tuple[type, bool | None]:
    """tqdm's bar for where the run is (`tqdm.auto`: a widget in a Jupyter notebook, text
    on a terminal) and its `disable`: a terminal's shows only on a TTY (a log or a pipe
    gets the run's lines, not hundreds of bar updates), a notebook's always (its output
    is no TTY)."""
    from tqdm.auto import tqdm

    notebook = any(cls.__module__ == "tqdm.notebook" for cls in tqdm.__mro__)
    return tqdm, (False if notebook else None)


def progress(total: float, desc: str, unit: str = "point", **options):
    """A progress bar (see `_bar`), cleared when done."""
    bar, disable = _bar()
    return bar(total=total, desc=desc, unit=unit, leave=False, disable=disable, **options)


def progress_over(items, desc: str, unit: str = "point"):
    """`items` with a progress bar, as `progress`."""
    bar, disable = _bar()
    return bar(items, desc=desc, unit=unit, leave=False, disable=disable)
