"""Limits of single IPOPT solves of one NLP: an iteration budget (IPOPT's own
`max_iter`, one nlpsol per budget), which makes a solve's outcome independent of the
machine's speed and load, and a wall-clock limit, only a safety net far above it — an
nlpsol iteration callback that asks IPOPT to stop once the current solve has passed its
deadline, so that one nlpsol can run some solves with a limit and others without."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Literal

import casadi as ca

Stop = Literal["iteration_budget", "time_limit"]
#: IPOPT's status for a solve stopped by each limit
STATUS = {"iteration_budget": "Maximum_Iterations_Exceeded",
          "time_limit": "Maximum_WallTime_Exceeded"}


@dataclass(frozen=True)
class SolveLimits:
    """At most `iterations` IPOPT iterations (None: the NLP's maximum) and `seconds` of
    wall time (None: no limit)."""

    iterations: int | None = None
    seconds: float | None = None


class SolveDeadline(ca.Callback):
    """The `iteration_callback` of an nlpsol: returns 1 (stop) once `deadline`
    (time.perf_counter seconds) has passed, 0 otherwise or when no deadline is set."""

    def __init__(self, n_x: int, n_g: int, n_p: int):
        ca.Callback.__init__(self)
        self._sizes = {"x": n_x, "f": 1, "g": n_g, "lam_x": n_x, "lam_g": n_g,
                       "lam_p": n_p}
        self.deadline: float | None = None
        self.expired = False
        self.construct("solve_deadline", {})

    def start(self, seconds: float | None) -> None:
        """Arm the deadline `seconds` from now for the next solve (None: no limit)."""
        self.deadline = None if seconds is None else time.perf_counter() + seconds
        self.expired = False

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._sizes[ca.nlpsol_out(i)], 1)

    def eval(self, args: list) -> list:
        if self.deadline is not None and time.perf_counter() > self.deadline:
            self.expired = True
        return [1 if self.expired else 0]


def stopped_by(stats: dict, deadline: SolveDeadline) -> Stop | None:
    """Which limit stopped a solve (its statistics' status set to the limit's)."""
    if deadline.expired:   # the callback's stop, by its reason
        stats.update(return_status=STATUS["time_limit"], success=False)
        return "time_limit"
    if stats["return_status"] == STATUS["iteration_budget"]:
        return "iteration_budget"
    return None
