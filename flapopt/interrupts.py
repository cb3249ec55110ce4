"""Ctrl-C and SIGTERM that always stop a run.

CasADi turns a KeyboardInterrupt raised inside IPOPT or a rootfinder into a solver
status (`NonIpopt_Exception_Thrown`) and returns normally, so an interrupt could be lost.
While `handling()` is active, SIGINT and SIGTERM are recorded before the
KeyboardInterrupt is raised, and `check()` — called after every solver call and before
anything is published — raises it again if one was received."""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator

_received: list[int] = []


class Interrupted(KeyboardInterrupt):
    """A run stopped by a signal; `exit_code` is 128 + the signal number."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.exit_code = 128 + signum


def _handler(signum: int, frame) -> None:
    _received.append(signum)
    raise Interrupted(signum)


def check() -> None:
    """Raise Interrupted if a signal arrived since `handling()` began."""
    if _received:
        raise Interrupted(_received[0])


@contextlib.contextmanager
def handling() -> Iterator[None]:
    """Record SIGINT and SIGTERM for the duration (main thread only)."""
    _received.clear()
    try:
        previous = {sig: signal.signal(sig, _handler) for sig in (signal.SIGINT,
                                                                    signal.SIGTERM)}
    except ValueError:   # not the main thread: leave the handlers alone
        yield
        return
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        _received.clear()
