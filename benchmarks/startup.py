"""Benchmark: start-up — what a problem kind costs to import, and a whole small run, with
the packages imported where they are used (now) against the same with the packages the
kinds used to import at start (matplotlib.pyplot, scipy.optimize) imported first.

Each measurement is a fresh interpreter (`python -c ...`), the two forms interleaved, the
median of 7; the ratio is eager / lazy. The whole run is `flapopt run
configs/studies/appendix_b1_phi_of_x.yaml` (a kinematics study, one figure) into a
temporary folder. Run (about a minute):

    python benchmarks/startup.py
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KINDS = ("static", "freqresp", "periodic", "optimize", "sweep", "kinematics")
EAGER = "import matplotlib.pyplot, scipy.optimize; "
RUN = ("import sys; from flapopt.cli import app; sys.argv = ['flapopt', 'run', {study!r}, "
       "'--out', {out!r}]; app()")
REPEATS = 7


def seconds(code: str) -> float:
    clock = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=False, capture_output=True,
                   cwd=ROOT)
    return time.perf_counter() - clock


def interleaved(lazy: str, eager: str) -> tuple[float, float]:
    a, b = [], []
    for _ in range(REPEATS):
        a.append(seconds(lazy))
        b.append(seconds(eager))
    return statistics.median(a), statistics.median(b)


def main() -> None:
    ratios, times = {}, {}
    baseline = statistics.median(seconds("pass") for _ in range(REPEATS))
    print(f"interpreter alone: {baseline:.3f} s")
    for kind in KINDS:
        code = f"import flapopt.problems.{kind}"
        lazy, eager = interleaved(code, EAGER + code)
        print(f"import {kind:11s}: {lazy:.2f} s, with the eager imports {eager:.2f} s "
              f"({eager / lazy:.2f}x)")
        ratios[f"import_{kind}"] = eager / lazy
        times[f"import_{kind}"] = lazy
    with tempfile.TemporaryDirectory() as folder:
        study = str(ROOT / "configs" / "studies" / "appendix_b1_phi_of_x.yaml")
        code = RUN.format(study=study, out=str(Path(folder) / "out"))
        lazy, eager = interleaved(code, EAGER + code)
    print(f"flapopt run appendix_b1_phi_of_x: {lazy:.2f} s, with the eager imports "
          f"{eager:.2f} s ({eager / lazy:.2f}x)")
    ratios["run_appendix_b1_phi_of_x"] = eager / lazy
    times.update(run_appendix_b1_phi_of_x=lazy, interpreter=baseline)
    print(json.dumps({"benchmark": "startup", "ratios": ratios, "seconds": times}))


if __name__ == "__main__":
    main()
