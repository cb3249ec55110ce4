"""What a run tells the person at the terminal while it works (progress lines go to
standard output, notes about the output to standard error through `publish.note`)."""

from __future__ import annotations


def say(message: str) -> None:
    """One progress line of a run, flushed at once."""
    print(f"  {message}", flush=True)
