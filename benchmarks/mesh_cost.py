"""Benchmark: the cost of a periodic orbit against the collocation mesh size.

For LF1203 (75 VDC / 75 VAC, linearised transmission, in air) and 20 to 320 Legendre
pieces of degree 4, each in a fresh process: the time to build the collocation equations,
the time of one orbit solved by Newton from its neighbour at 36.9 Hz (a sweep's step),
the Newton steps it took, and the process's peak memory. Prints the table and the growth
of each column per doubling of the mesh (2.0 is linear). Run:

    python benchmarks/mesh_cost.py
"""

from __future__ import annotations

import json
import subprocess
import sys

INTERVALS = (20, 40, 80, 160, 320)
DEGREE = 4

CHILD = """
import json, resource, time
from pathlib import Path
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind
device = Device.from_config(load_device(Path({root!r}) / "configs/devices/lf1203.yaml"))
bound = bind(device, "air", "linearised")
start = time.perf_counter()
solver = PeriodicOrbitSolver(bound.model, CollocationMesh({intervals}, {degree}))
build = time.perf_counter() - start
near = solver.solve_from_rest(Drive(36.9, 75.0, 75.0), bound.p, bound.reference)
best = float("inf")
for _ in range(5):
    start = time.perf_counter()
    orbit = solver.solve(Drive(37.0, 75.0, 75.0), bound.p, near.z)
    best = min(best, time.perf_counter() - start)
print(json.dumps({{"unknowns": solver.size, "build_s": build, "orbit_s": best,
                   "newton_steps": orbit.iterations, "converged": orbit.converged,
                   "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
"""


def main() -> None:
    from pathlib import Path

    root = str(Path(__file__).resolve().parents[1])
    rows = []
    for intervals in INTERVALS:
        out = subprocess.run([sys.executable, "-c", CHILD.format(
            root=root, intervals=intervals, degree=DEGREE)], capture_output=True, text=True,
            check=True).stdout.strip().splitlines()[-1]
        rows.append({"intervals": intervals, **json.loads(out)})
    print(f"{'pieces':>6} {'unknowns':>8} {'build s':>8} {'orbit ms':>9} {'Newton':>6} "
          f"{'peak MB':>8}")
    for r in rows:
        print(f"{r['intervals']:>6} {r['unknowns']:>8} {r['build_s']:>8.2f} "
              f"{r['orbit_s'] * 1e3:>9.2f} {r['newton_steps']:>6} {r['peak_mb']:>8.0f}")
    first, last = rows[0], rows[-1]
    doublings = len(rows) - 1
    growth = {key: (last[key] / first[key]) ** (1 / doublings)
              for key in ("build_s", "orbit_s")}
    growth["memory_above_interpreter"] = ((last["peak_mb"] - 100) / (first["peak_mb"] - 100)
                                          ) ** (1 / doublings)
    print("growth per doubling of the mesh (2.0 is linear): " + ", ".join(
        f"{k} {v:.2f}" for k, v in growth.items()))
    print(json.dumps({"benchmark": "mesh_cost", "ratios": {f"{k}_per_doubling": v
                                                            for k, v in growth.items()},
                      "seconds": {f"{r['intervals']}_{k}": r[k] for r in rows
                                  for k in ("build_s", "orbit_s")}}))


if __name__ == "__main__":
    main()
