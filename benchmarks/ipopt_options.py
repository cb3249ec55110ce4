"""Benchmark: IPOPT's start in the design NLP — its initial bound multipliers and barrier
parameter — over multi-start runs.

The design NLP starts IPOPT's bound multipliers at mu / slack (`bound_mult_init_method:
mu-based`, `optimize.ipopt`) instead of IPOPT's default, 1 for every bound (`constant`),
and keeps IPOPT's initial barrier parameter, 0.1. A smaller one (`mu_init` 1e-3) keeps the
first iterates nearer a start that is already a converged orbit (a barrier of 0.1 on ~1000
inequality rows outweighs the scaled objective, 1), but it was not adopted: measured here
(2026-12-21) it saved 14 % of the redesign's iterations but brought 5 of hover's 9 starts
to its best optimum against 7. This runs the same starts of two studies with each setting
and compares the iterations, the solve time (IPOPT alone, without the start sweeps) and
how many starts reach the study's best optimum, each against the first setting:

  max_lift_per_weight  the initial design and the study's 8 random starts (no time limit);
  hover                the initial design and 8 of its Latin-hypercube starts, each with
                       the study's iteration budget and safety net (`start_limits`).

Run (about 10 minutes here):

    python benchmarks/ipopt_options.py
"""

from __future__ import annotations

import json
from pathlib import Path

from flapopt.problems import KINDS
from flapopt.problems.optimize import build_optimization, start_limits

from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "configs" / "studies"
CASES = (("max_lift_per_weight", 8), ("hover", 8))
SETTINGS = {"constant": {"ipopt.bound_mult_init_method": "constant", "ipopt.mu_init": 0.1},
            "mu-based": {"ipopt.bound_mult_init_method": "mu-based", "ipopt.mu_init": 0.1},
            "mu 1e-3": {"ipopt.bound_mult_init_method": "mu-based", "ipopt.mu_init": 1e-3}}
BASELINE = "constant"


def run_starts(study, options: dict, starts: int) -> list:
    """The solutions from the study's initial design and its first `starts` draws
    (None where the draw has no start orbit or the model is undefined there)."""
    s = study.settings
    built = build_optimization(study, options)
    optimizer = built.optimizer
    draws = [{v.name: v.initial for v in built.variables},
             *optimizer.random_starts(starts, s.multistart.seed, s.multistart.sampling)]
    return [optimizer.solve_from(values, built.window, start_limits(s)) for values in draws]


def main() -> None:
    seconds, iterations, ratios, best_counts = {}, {}, {}, {}
    for name, starts in CASES:
        study = load_study(STUDIES / f"{name}.yaml", KINDS)
        runs = {label: run_starts(study, options, starts) for label, options in SETTINGS.items()}
        solved = [r for results in runs.values() for r in results if r is not None]
        best = max(r.objective for r in solved if r.success)
        print(f"\n== {name}: {starts + 1} starts, best optimum found {best:.6g}")
        print(f"   {'setting':10s} {'iterations':>10s} {'IPOPT [s]':>10s} {'succeeded':>10s} "
              f"{'at best':>8s}")
        for label, results in runs.items():
            done = [r for r in results if r is not None]
            at_best = sum(r.success and abs(r.objective - best) <= 1e-4 * abs(best)
                          for r in done)
            seconds[f"{name}_{label}"] = sum(r.wall_time_s for r in done)
            iterations[f"{name}_{label}"] = sum(r.iterations for r in done)
            best_counts[f"{name}_{label}"] = at_best
            print(f"   {label:10s} {iterations[f'{name}_{label}']:10d} "
                  f"{seconds[f'{name}_{label}']:10.2f} {sum(r.success for r in done):10d} "
                  f"{at_best:8d}")
        for label in list(SETTINGS)[1:]:
            key = f"{name}_{BASELINE}/{label}"
            ratios[f"{key}_iterations"] = (iterations[f"{name}_{BASELINE}"]
                                           / iterations[f"{name}_{label}"])
            ratios[f"{key}_seconds"] = seconds[f"{name}_{BASELINE}"] / seconds[f"{name}_{label}"]
            print(f"   {BASELINE} / {label}: {ratios[f'{key}_iterations']:.2f}x iterations, "
                  f"{ratios[f'{key}_seconds']:.2f}x IPOPT time")
    print(json.dumps({"benchmark": "ipopt_options", "ratios": ratios, "seconds": seconds,
                      "iterations": iterations, "starts_at_best": best_counts}))


if __name__ == "__main__":
    main()
