"""Benchmark: a 2-D sweep serial against 2 Dask workers on this machine, and the Dask
scheduler's overhead per task.

The sweep: LF1203 (linearised transmission, in air, 75 VDC) over 6 AC voltages x 14
pitch-hinge widths, each point a periodic branch over 30-45 Hz (its peak lift and flap
resonance), in chunks of 3 neighbouring points. It runs (a) serially in this process and
(b) on a LocalCluster of 2 worker processes started for the run (start-up included),
and must give the same points. Then 400 empty tasks measure the scheduler's cost per task
on a running cluster, from which the script states how long a task must run to keep 1000
workers busy. Run:

    python benchmarks/dask_sweep.py
"""

from __future__ import annotations

import dataclasses
import json
import tempfile
import time
from pathlib import Path

import yaml
from flapopt.problems import KINDS, run_kind
from flapopt.problems import sweep as sweep_kind

from flapopt.study import Execution, load_study

ROOT = Path(__file__).resolve().parents[1]
STUDY = {
    "name": "dask_benchmark", "device": str(ROOT / "configs" / "devices" / "lf1203.yaml"),
    "problem": "sweep", "settings": {
        "over": [{"path": "drive.ac", "start": "25 V", "stop": "75 V", "num": 6},
                 {"path": "wing.pitch_hinge.width", "start": "4 mm", "stop": "6 mm",
                  "num": 14}],
        "analysis": {"problem": "periodic", "settings": {
            "environment": "air", "kinematics": "linearised",
            "drives": [{"dc": "75 V", "ac": "75 V"}],
            "frequency": {"start": "30 Hz", "stop": "45 Hz", "points": 31},
            "mesh": {"intervals": 40, "degree": 4}}},
        "outputs": ["peak_mean_lift_uN", "flap_resonance_hz"],
        "executor": {"kind": "serial", "chunk_size": 3}}}
#: share of the scheduler's time that may go to bookkeeping at scale
SCHEDULER_SHARE = 0.1


def timed_run(study) -> tuple[float, dict]:
    start = time.perf_counter()
    result = run_kind(sweep_kind, study)
    return time.perf_counter() - start, result.summary


def scheduler_overhead(tasks: int = 400) -> float:
    """Seconds of scheduler and transport per empty task on a running 2-worker cluster."""
    import logging

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        client.gather(client.map(abs, range(50), pure=False))      # warm up
        start = time.perf_counter()
        client.gather(client.map(abs, range(tasks), pure=False))
        return (time.perf_counter() - start) / tasks


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "dask_benchmark.yaml"
        path.write_text(yaml.safe_dump(STUDY))
        study = load_study(path, KINDS)
        serial_s, serial = timed_run(study)
        dask_s, dask = timed_run(dataclasses.replace(study, execution=Execution(workers=2)))
    same = [p["outputs"] for p in serial["points"]] == [p["outputs"] for p in dask["points"]]
    overhead = scheduler_overhead()
    per_point = serial["executor"]["seconds_per_point"]
    task_s = 1000 * overhead / SCHEDULER_SHARE
    print(f"{serial['points_total']} points, {serial['executor']['chunks']} chunks of 3, "
          f"{per_point:.2f} s per point")
    print(f"  serial:          {serial_s:7.1f} s")
    print(f"  dask, 2 workers: {dask_s:7.1f} s (cluster start-up included): "
          f"{serial_s / dask_s:.2f} x, parallel efficiency {serial_s / dask_s / 2:.0%}")
    print(f"  same points on both: {same}; seconds per point on the workers "
          f"{dask['executor']['seconds_per_point']:.2f}, cluster start-up "
          f"{dask['executor']['startup_s']:.1f} s")
    print(f"  scheduler overhead: {overhead * 1e3:.2f} ms per task; for 1000 workers to keep "
          f"the scheduler below {SCHEDULER_SHARE:.0%} busy a task must last >= {task_s:.1f} "
          f"s, i.e. >= {task_s / per_point:.0f} such points per task")
    print(json.dumps({"benchmark": "dask_sweep",
                      "ratios": {"serial_over_dask_2_workers": serial_s / dask_s},
                      "seconds": {"serial": serial_s, "dask_2_workers": dask_s,
                                  "scheduler_overhead_per_task": overhead,
                                  "per_point": per_point,
                                  "task_for_1000_workers": task_s},
                      "same_points": same}))


if __name__ == "__main__":
    main()
