"""Benchmark: what each one-off build costs, and what a cache of it between runs would save.

For each layer a run builds, the build time against the time CasADi takes to read the
same Functions back from their serialised form (in memory: no disk, the most favourable
case for a cache), and the size of that form:

  model        the device's equations of motion (Lagrange's equations from the energies,
               the wing's quadratures), LF1203 in air, exact kinematics;
  collocation  the orbit residual expanded to SX and its Jacobian (40 x degree 4);
  NLP Hessian  the design NLP's Lagrangian Hessian (the difference to the same NLP built
               for IPOPT's limited-memory Hessian), SUEX study (6 design variables) and
               hover study (24): assembled from per-interval kernels since issue 29, a
               few tenths of a second (benchmarks/design_nlp_scaling.py compares it with
               the whole NLP expanded to SX).

A ratio build / read near 1 means a cache would save nothing. Run (about a minute here):

    python benchmarks/build_costs.py
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import casadi as ca
from flapopt.problems import KINDS
from flapopt.problems.optimize import build_optimization

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import PeriodicOrbitSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import Model
from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
MODEL_FUNCTIONS = ("kinetic", "potential", "mass_matrix", "potential_gradient",
                   "generalized_force", "acceleration", "state_derivative", "outputs",
                   "derived_parameters", "state_derivative_c", "outputs_c",
                   "reference_coordinates")


def read_back(functions: list[ca.Function]) -> tuple[float, float]:
    """Seconds to read the Functions back from their serialised form, and its megabytes."""
    serializer = ca.StringSerializer()
    serializer.pack(functions)
    data = serializer.encode()
    clock = time.perf_counter()
    ca.StringDeserializer(data).unpack()
    return time.perf_counter() - clock, len(data) / 1e6


def model_layer(device: Device) -> tuple[float, list[ca.Function], Model]:
    clock = time.perf_counter()
    model = device.kind.build_model(device, "air", "exact", "linear", "quasi_steady")
    return time.perf_counter() - clock, [getattr(model, n) for n in MODEL_FUNCTIONS], model


def collocation_layer(model: Model) -> tuple[float, list[ca.Function]]:
    clock = time.perf_counter()
    solver = PeriodicOrbitSolver(model, CollocationMesh(40, 4))
    return time.perf_counter() - clock, [solver.residual, solver.jacobian]


def hessian_layer(name: str) -> tuple[float, list[ca.Function]]:
    study = load_study(ROOT / "configs" / "studies" / f"{name}.yaml", KINDS)
    exact = build_optimization(study)
    quasi_newton = build_optimization(study, {"ipopt.hessian_approximation": "limited-memory"})
    return (exact.build_time - quasi_newton.build_time,
            [exact.problem.nlp.get_function("nlp_hess_l")])


def main() -> None:
    device = Device.from_config(load_device(ROOT / "configs" / "devices" / "lf1203.yaml"))
    build, functions, model = model_layer(device)
    layers = {"model": (build, functions), "collocation": collocation_layer(model),
              "suex_nlp_hessian": hessian_layer("max_lift_per_weight_suex"),
              "hover_nlp_hessian": hessian_layer("hover")}
    ratios, seconds = {}, {}
    print(f"{'layer':20s} {'build [s]':>10s} {'read back [s]':>14s} {'MB':>8s} "
          f"{'build/read':>11s}")
    for name, (build, functions) in layers.items():
        read, megabytes = read_back(functions)
        print(f"{name:20s} {build:10.3f} {read:14.3f} {megabytes:8.1f} {build / read:10.2f}x")
        ratios[f"{name}_build_over_read"] = build / read
        seconds.update({f"{name}_build": build, f"{name}_read": read})
    print(json.dumps({"benchmark": "build_costs", "ratios": ratios, "seconds": seconds}))


if __name__ == "__main__":
    main()
