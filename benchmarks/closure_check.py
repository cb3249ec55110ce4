"""Benchmark: the closure check that verifies every orbit (one period re-integrated by
CVODES, `PeriodIntegrator.closure_error`) on the virtual machine against the compiled
right-hand side and Jacobian (`flapopt.compiled`, a warm cache), beside the orbit's own
Newton solve.

LF1203 with the exact slider-rocker kinematics at 75 VDC / 75 VAC, its steady states
30-45 Hz (the arclength branch of configs/studies/lf1203_periodic_nonlinear.yaml, 40 x 4
collocation). For each converged orbit of the branch: the closure check with each form,
and one Newton solve of the orbit from its neighbour (the cost of an orbit in a sweep).
Times are CPU seconds of this process (time.process_time), so another job on the
machine does not inflate them; the cold compile (an empty cache) is timed apart. Prints
one JSON line with the ratios virtual machine / compiled and closure / orbit, and the
largest difference of the closure errors of the two forms. Run (about 1 minute here):

    python benchmarks/closure_check.py
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from flapopt import compiled
from flapopt.analysis.continuation import FrequencyGrid, frequency_branch
from flapopt.analysis.periodic import PeriodicOrbitSolver
from flapopt.analysis.simulation import PeriodIntegrator
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5


def cpu_seconds(action, repeats: int = REPEATS) -> float:
    """Mean CPU seconds of one call."""
    start = time.process_time()
    for _ in range(repeats):
        action()
    return (time.process_time() - start) / repeats


def main() -> None:
    device = Device.from_config(load_device(ROOT / "configs" / "devices" / "lf1203.yaml"))
    bound = bind(device, "air", "exact")
    solver = PeriodicOrbitSolver(bound.model)
    branch = frequency_branch(solver, bound, 75.0, 75.0, FrequencyGrid(30.0, 45.0, 16))
    orbits = [o for o in branch.orbits if o.converged]
    with tempfile.TemporaryDirectory() as cache:
        os.environ[compiled.CACHE_ENV] = cache
        os.environ[compiled.MODE_ENV] = "off"
        machine = PeriodIntegrator(bound.model)
        os.environ[compiled.MODE_ENV] = "on"
        clock = time.perf_counter()
        native = PeriodIntegrator(bound.model)
        cold = time.perf_counter() - clock
        assert native.compiled is not None, "no C compiler: nothing to compare"
        vm = sum(cpu_seconds(lambda o=o: machine.closure_error(o)) for o in orbits)
        fast = sum(cpu_seconds(lambda o=o: native.closure_error(o)) for o in orbits)
        newton = sum(cpu_seconds(lambda a=a, b=b: solver.solve(b.drive, b.p, a.z))
                     for a, b in zip(orbits, orbits[1:], strict=False))
        difference = max(abs(machine.closure_error(o) - native.closure_error(o))
                         for o in orbits)
        largest = max(machine.closure_error(o) for o in orbits)
    n = len(orbits)
    print(f"{n} orbits: closure check {1e3 * vm / n:.2f} ms (virtual machine), "
          f"{1e3 * fast / n:.2f} ms (compiled); an orbit's Newton solve "
          f"{1e3 * newton / (n - 1):.2f} ms; cold compile {cold:.1f} s; closure errors "
          f"differ by at most {difference:.1e} (largest {largest:.1e})")
    print(json.dumps({"benchmark": "closure_check",
                      "ratios": {"closure_vm_over_compiled": vm / fast,
                                 "closure_vm_over_orbit": (vm / n) / (newton / (n - 1)),
                                 "closure_compiled_over_orbit":
                                     (fast / n) / (newton / (n - 1))},
                      "seconds": {"closure_vm": vm / n, "closure_compiled": fast / n,
                                  "orbit_newton": newton / (n - 1), "compile_cold": cold},
                      "closure_error_difference": difference,
                      "orbits": n}))


if __name__ == "__main__":
    main()
