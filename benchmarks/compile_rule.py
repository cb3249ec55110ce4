"""Benchmark: what compiling the design NLP's kernels costs and pays, and that a cold
cache under `FLAPOPT_COMPILE=auto` does not make a run slower than the virtual machine.

The hover study's NLP, built and solved from its initial design (the best orbit of its
start sweep) in a fresh interpreter for each mode, the modes interleaved, three rounds:

  off          CasADi's virtual machine;
  auto, cold   an empty cache: the run on the virtual machine, the kernels compiled
               by a background process once it has exited (at nice 19);
  on, cold     an empty cache: the run compiles before the solve and waits;
  on, warm     the libraries in the cache.

Ratios against `off` (medians of the rounds): above 1 is slower than the virtual machine.
What compiling costs the run that waits for it is `on, cold` less `on, warm` (printed as
`compile_cold`; the target: at most 15 s on two cores).
The background compiler of `auto` is left to finish between rounds. Run (about 5
minutes):

    python benchmarks/compile_rule.py
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROUNDS = 3
CODE = """
import time
clock = time.perf_counter()
from pathlib import Path
from flapopt.problems import KINDS
from flapopt.problems.optimize import build_optimization
from flapopt.study import load_study
study = load_study(Path({study!r}), KINDS)
built = build_optimization(study)
optimizer = built.optimizer
start = optimizer.start({{v.name: v.initial for v in built.variables}}, built.window)
solution = optimizer.solve(start)
print(time.perf_counter() - clock, solution.iterations, solution.objective)
"""


def run(mode: str, cache: Path) -> tuple[float, str]:
    env = {**os.environ, "FLAPOPT_COMPILE": mode, "FLAPOPT_CACHE_DIR": str(cache),
           "OPENBLAS_NUM_THREADS": "1"}
    code = CODE.format(study=str(ROOT / "configs" / "studies" / "hover.yaml"))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    return float(out[0]), " ".join(out[1:])


def wait_for_background(cache: Path, seconds: float = 300.0) -> None:
    deadline = time.monotonic() + seconds
    while any((cache / "compiled").glob("*.job")) and time.monotonic() < deadline:
        time.sleep(1.0)


def main() -> None:
    times: dict[str, list[float]] = {"off": [], "auto_cold": [], "on_cold": [],
                                     "on_warm": []}
    results = set()
    with tempfile.TemporaryDirectory() as folder:
        for k in range(ROUNDS):
            warm = Path(folder) / "warm"
            for label, mode, cache in (("off", "off", Path(folder) / "unused"),
                                       ("auto_cold", "auto", Path(folder) / f"auto{k}"),
                                       ("on_cold", "on", Path(folder) / f"on{k}"),
                                       ("on_warm", "on", warm)):
                if label == "on_warm" and not (warm / "compiled").exists():
                    run("on", warm)          # fill the warm cache once
                seconds, result = run(mode, cache)
                times[label].append(seconds)
                results.add(result)
                print(f"round {k + 1}: {label:9s} {seconds:6.1f} s  ({result})", flush=True)
                if label == "auto_cold":
                    wait_for_background(cache)
    median = {label: statistics.median(v) for label, v in times.items()}
    ratios = {f"{label}_over_off": median[label] / median["off"] for label in median
              if label != "off"}
    median["compile_cold"] = median["on_cold"] - median["on_warm"]
    print(f"same iterations and optimum in every mode: {len(results) == 1}")
    print(f"a cold compile costs the run that waits for it {median['compile_cold']:.1f} s")
    print(json.dumps({"benchmark": "compile_rule", "ratios": ratios,
                      "seconds": median}))


if __name__ == "__main__":
    main()
