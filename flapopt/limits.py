"""Limits on the size of what a study may ask for, checked before anything is built."""

from __future__ import annotations

import os


class LimitError(ValueError):
    """A request larger than this machine can hold; the message names the field."""


def available_memory() -> int:
    """Bytes of memory available to a new allocation (MemAvailable of /proc/meminfo,
    else the physical memory)."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(needed: float, field: str, fraction: float = 0.5) -> None:
    """Refuse a request estimated to need more than `fraction` of the available memory."""
    available = available_memory()
    if needed > fraction * available:
        raise LimitError(f"{field}: needs about {needed / 2**30:.1f} GiB, more than "
                         f"{fraction:.0%} of the {available / 2**30:.1f} GiB available; "
                         "use a smaller size")
