"""CasADi's OpenBLAS runs one thread in every process that builds an IPOPT solver, unless
the user chose a count: a design study's record does not depend on the machine's cores or
on how flapopt was started (command line or Python)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from flapopt.blas_threads import THREADS_ENV, casadi_openblas

PROBE = """
import casadi as ca
from flapopt.blas_threads import casadi_openblas, pin_solver_threads
library = casadi_openblas()
before = library.openblas_get_num_threads()
x = ca.SX.sym("x")
# IPOPT (and MUMPS with it) loaded first: the solvers' library is the one pinned
solver = ca.nlpsol("probe", "ipopt", {"x": x, "f": (x - 1) ** 2},
                   {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False})
pinned = pin_solver_threads()
print(before, pinned, library.openblas_get_num_threads())
"""

needs_library = pytest.mark.skipif(casadi_openblas() is None,
                                   reason="this CasADi carries no OpenBLAS of its own")


def _probe(**environment: str) -> list[int]:
    env = {k: v for k, v in os.environ.items() if k != THREADS_ENV} | environment
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    return [int(n) for n in out[-3:]]


@needs_library
def test_one_thread_unless_chosen():
    _, pinned, after = _probe()   # before: OpenBLAS's own count (a thread per usable CPU)
    assert pinned == after == 1


@needs_library
def test_a_chosen_thread_count_is_kept():
    assert _probe(**{THREADS_ENV: "2"}) == [2, 2, 2]
