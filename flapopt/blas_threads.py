"""One thread for the BLAS inside CasADi's solvers, whatever started the process.

CasADi's wheels carry their own OpenBLAS (`libcasadi-tp-openblas`), which IPOPT's linear
solver (MUMPS) calls for its dense fronts. OpenBLAS splits a product over as many threads
as the machine has cores, and how it splits it changes the order of the sums: the
factorised KKT matrix differs in its last bits, IPOPT takes another path, and a multi-start
start ends after another number of iterations, or elsewhere. Measured on hover.yaml
(2026-12-25, this two-core machine): one BLAS thread gives the committed 105, 161 and 118
iterations of the initial design and the first two converging starts, two threads 85, 123
and 94 — the same optimum, another multi-start record. A design study's record must not
depend on the core count of the machine or on whether it ran from the command line or
from Python, so flapopt asks CasADi's OpenBLAS for one thread before it builds an IPOPT
solver. flapopt's own parallelism is across processes (Dask workers), and one thread is
not slower for these matrices (see `flapopt.cli`).

A user who sets `OPENBLAS_NUM_THREADS` keeps that number (the records may then differ
from the committed ones); a CasADi built against another BLAS is left as it is.
"""

from __future__ import annotations

import ctypes
import os
from functools import cache
from pathlib import Path

import casadi as ca

#: the environment variable through which a user chooses the thread count
THREADS_ENV = "OPENBLAS_NUM_THREADS"
#: the name IPOPT's MUMPS links it by (its soname), next to CasADi's own libraries: a wheel
#: carries copies, not links, under the other names, and loading one of those would give
#: the process a second OpenBLAS that no solver calls
LIBRARY = "libcasadi-tp-openblas.so.0"


def casadi_openblas() -> ctypes.CDLL | None:
    """CasADi's own OpenBLAS, loaded (the library IPOPT's MUMPS calls), or None if this
    CasADi carries none."""
    path = Path(ca.__file__).parent / LIBRARY
    if not path.exists():
        return None
    library = ctypes.CDLL(str(path))
    return library if hasattr(library, "openblas_set_num_threads") else None


@cache
def pin_solver_threads() -> int | None:
    """Set CasADi's OpenBLAS to one thread unless `OPENBLAS_NUM_THREADS` says otherwise
    (once a process); the thread count it then has, None without that library."""
    library = casadi_openblas()
    if library is None:
        return None
    if THREADS_ENV not in os.environ:
        library.openblas_set_num_threads(1)
    return int(library.openblas_get_num_threads())
