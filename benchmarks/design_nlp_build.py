"""Benchmark: the hover design NLP's build (issue 29's target: <= 0.5 s with a warm compile
cache) — on CasADi's virtual machine and with compiled kernels from a warm cache, in one
process, each the least of five builds (CPU seconds of this process, and wall seconds).

The hover study's model, 27 design variables and limits on its 40 x 4 mesh
(configs/studies/hover.yaml), `DesignProblem` as `optimize` builds it: the kernels, their
MX graph, IPOPT's nlpsol; with compiled kernels also their cache keys
(`KernelForm.identities`) and loading the libraries. The first compiled build fills the
cache if it is cold (not counted). Run (about a minute):

    python benchmarks/design_nlp_build.py

Measured 2026-12-21 on this 2-core machine beside the test suite on the other core:
virtual machine 0.341 s, compiled 0.355 s (CPU and wall alike) — the target met (0.71x).
Before this session's changes the compiled build was 0.66 s CPU (0.59 s with the virtual
machine's derivative graph no longer built, while each derived kernel was still
serialised for its cache key).
"""

from __future__ import annotations

import json
import os
import time

from design_nlp_scaling import Case

from flapopt import compiled
from flapopt.optimize.nlp import DesignProblem

BUILDS = 5


def build_seconds(case: Case, mode: str) -> tuple[float, float]:
    """The least CPU and wall seconds of BUILDS builds of the hover NLP in `mode`."""
    os.environ[compiled.MODE_ENV] = mode
    cpu, wall = [], []
    for _ in range(BUILDS):
        start_cpu, start_wall = time.process_time(), time.perf_counter()
        DesignProblem(case.model, case.variables, "lift_per_weight", case.limits,
                      solver=case.solver, providers=case.providers)
        cpu.append(time.process_time() - start_cpu)
        wall.append(time.perf_counter() - start_wall)
    return min(cpu), min(wall)


def main() -> None:
    case = Case(40)
    os.environ[compiled.MODE_ENV] = "on"
    DesignProblem(case.model, case.variables, "lift_per_weight", case.limits,
                  solver=case.solver, providers=case.providers)     # the cache warm
    vm_cpu, vm_wall = build_seconds(case, "off")
    compiled_cpu, compiled_wall = build_seconds(case, "on")
    print(f"hover NLP build, least of {BUILDS}: virtual machine {vm_cpu:.3f} s CPU "
          f"({vm_wall:.3f} s wall), compiled {compiled_cpu:.3f} s CPU "
          f"({compiled_wall:.3f} s wall); target 0.5 s")
    print(json.dumps({"benchmark": "design_nlp_build",
                      "ratios": {"compiled_cpu_over_target_0.5s": compiled_cpu / 0.5,
                                 "compiled_wall_over_target_0.5s": compiled_wall / 0.5,
                                 "compiled_over_vm_cpu": compiled_cpu / vm_cpu},
                      "seconds": {"vm_cpu": vm_cpu, "vm_wall": vm_wall,
                                  "compiled_cpu": compiled_cpu,
                                  "compiled_wall": compiled_wall}}))


if __name__ == "__main__":
    main()
