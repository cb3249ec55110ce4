"""Benchmark: what the build cache saves, study by study.

Each study runs twice with `flapopt run` in a fresh process, both times with the same
cache folder, empty before the first run:

  cold  the device models are built (and stored);
  warm  they are read back.

Prints, per study, the wall time of each run, the seconds spent building (cold) and
reading back (warm) as the run reports them ("build cache: ..." line), and the ratios.
The collocation equations and the design NLP's derivatives are built in both runs (the
cache keeps the models only); what entries for them would cost and save is measured in
this process at the end (SUEX study): build, write and read-back times and sizes. Run
(about a minute here):

    python benchmarks/build_cache.py
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "configs" / "studies"
CASES = ("lf1203_freqresp", "lf1203_periodic", "robobee_periodic", "max_lift_per_weight_suex")
CACHE_LINE = re.compile(r"build cache: (\d+) of (\d+) builds read back \(([\d.]+) s\), "
                        r"(\d+) built \(([\d.]+) s\)")


def run_study(name: str, out: Path, cache: Path) -> tuple[float, dict]:
    """Wall time of one `flapopt run` in a fresh interpreter and its cache line."""
    command = Path(sys.executable).with_name("flapopt")   # the installed console script
    start = time.perf_counter()
    done = subprocess.run([str(command), "run", str(STUDIES / f"{name}.yaml"), "--out",
                           str(out)], check=True, capture_output=True, text=True,
                          env={**os.environ, "FLAPOPT_CACHE_DIR": str(cache)})
    wall = time.perf_counter() - start
    match = CACHE_LINE.search(done.stdout)
    if match is None:
        raise RuntimeError(f"{name}: no build cache line in its output")
    hits, total, loading, built, building = match.groups()
    return wall, {"hits": int(hits), "builds": int(total), "seconds_loading": float(loading),
                  "built": int(built), "seconds_building": float(building)}


def not_kept(folder: Path) -> dict[str, float]:
    """What entries for the collocation equations and the design NLP's Lagrangian Hessian
    would cost and save (SUEX study): build, write and read-back seconds and megabytes."""
    from flapopt.problems import KINDS
    from flapopt.problems.optimize import build_optimization

    from flapopt.build_cache import read_entry, write_entry
    from flapopt.study import load_study

    study = load_study(STUDIES / "max_lift_per_weight_suex.yaml", KINDS)
    built = build_optimization(study)
    # the same NLP without its exact Hessian: the difference is the Hessian's build
    quasi_newton = build_optimization(study, {"ipopt.hessian_approximation": "limited-memory"})
    solver = built.problem.solver
    clock = time.perf_counter()
    type(solver)(solver.model, solver.mesh)
    measured = {"collocation_build": time.perf_counter() - clock,
                "nlp_build": built.build_time,
                "hessian_build": built.build_time - quasi_newton.build_time}
    hessian = built.problem.nlp.get_function("nlp_hess_l")
    for label, functions in (("collocation", {"residual": solver.residual,
                                              "jacobian": solver.jacobian}),
                             ("hessian", {"hessian": hessian})):
        path = folder / f"{label}.casadi-entry"
        clock = time.perf_counter()
        write_entry(path, label, functions, {})
        measured[f"{label}_write"] = time.perf_counter() - clock
        clock = time.perf_counter()
        read_entry(path, label)
        measured[f"{label}_read"] = time.perf_counter() - clock
        measured[f"{label}_megabytes"] = path.stat().st_size / 1e6
    print("\nnot kept (SUEX study, this process):")
    print(f"  collocation equations: build {measured['collocation_build']:.2f} s, write "
          f"{measured['collocation_write']:.2f} s, read back "
          f"{measured['collocation_read']:.2f} s, {measured['collocation_megabytes']:.1f} MB")
    print(f"  design NLP: build {measured['nlp_build']:.2f} s, of which its Lagrangian "
          f"Hessian {measured['hessian_build']:.2f} s; the Hessian would write in "
          f"{measured['hessian_write']:.2f} s and read back in "
          f"{measured['hessian_read']:.2f} s, {measured['hessian_megabytes']:.1f} MB")
    return measured


def main() -> None:
    ratios, seconds = {}, {}
    print(f"{'study':28s} {'cold [s]':>9s} {'warm [s]':>9s} {'builds':>7s} "
          f"{'build [s]':>10s} {'read [s]':>9s} {'build/read':>10s} {'cold/warm':>10s}")
    with tempfile.TemporaryDirectory() as folder:
        for name in CASES:
            cache = Path(folder) / f"cache-{name}"
            cold, first = run_study(name, Path(folder) / f"{name}-cold", cache)
            warm, second = run_study(name, Path(folder) / f"{name}-warm", cache)
            if second["built"] or second["hits"] != first["builds"]:
                raise RuntimeError(f"{name}: the second run built {second['built']} of "
                                   f"{second['builds']}")
            build, read = first["seconds_building"], max(second["seconds_loading"], 1e-3)
            print(f"{name:28s} {cold:9.2f} {warm:9.2f} {first['builds']:7d} {build:10.2f} "
                  f"{read:9.2f} {build / read:9.1f}x {cold / warm:9.2f}x")
            ratios[f"{name}_build_over_read"] = build / read
            ratios[f"{name}_cold_over_warm"] = cold / warm
            seconds.update({f"{name}_cold": cold, f"{name}_warm": warm,
                            f"{name}_build": build, f"{name}_read": read})
        os.environ["FLAPOPT_CACHE_DIR"] = "off"
        measured = not_kept(Path(folder))
    ratios["collocation_build_over_read"] = (measured["collocation_build"]
                                             / measured["collocation_read"])
    ratios["hessian_build_over_read"] = measured["hessian_build"] / measured["hessian_read"]
    seconds.update({key: value for key, value in measured.items() if "megabytes" not in key})
    print(json.dumps({"benchmark": "build_cache", "ratios": ratios, "seconds": seconds}))


if __name__ == "__main__":
    main()
