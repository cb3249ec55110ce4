"""Benchmark: the cost of tuning each device's drive (`tune:`) against the orbit alone and
against re-tuning by an inner optimize.

LF1203 at its 75 VDC / 75 VAC, 37 Hz operating point (linearised transmission, 40 x 4
collocation, as configs/studies/lf1203_tolerances.yaml), under the limits of
max_lift_per_weight_suex.yaml (hinge bending with a safety factor 1.5, |psi| <= 60 deg,
90 deg of flap, 5 deg from the dead point; buckling left out: it binds below LF1203's
resonance); the same DEVICES devices drawn from lf1203_tolerances.yaml's tolerances (O, A
and B one film) are evaluated, each warm-started from the nominal device, by

  (a) the periodic analysis at the fixed drive (`OrbitPoint`: Newton, re-integration,
      Floquet multipliers): the cost of an orbit;
  (b) the tuned periodic analysis (`TunedOrbitPoint`): frequency and AC amplitude chosen
      by the drive NLP, then (a) at the tuned drive;
  (c) an inner optimize of the same two drive variables under the same limits
      (`OptimumPoint`, as a tolerance study with `analysis: {problem: optimize}` does):
      from the nominal optimum and from its start sweep over the frequency window, the
      better verified optimum kept.

Prints one JSON line: seconds per device of each, the ratios (b)/(a) and (c)/(b), the
one-off builds, and the largest difference of the tuned lift-to-weight between (b) and
(c) (they solve the same problem). Run:

    python benchmarks/tuning.py
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from flapopt.problems import KINDS
from flapopt.problems.tolerance import prepared
from flapopt.problems.tolerance_draws import monte_carlo, parameter_values

from flapopt.documents import exact_text
from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
DEVICES = 16
MESH = {"intervals": 40, "degree": 4}
ORBIT = {"environment": "air", "kinematics": "linearised", "mesh": MESH}
LIMITS = {"yield_safety_factor": 1.5, "buckling": None, "max_flap_pp": "90 deg",
          "max_pitch": "60 deg", "toggle_margin": "5 deg"}
FREQUENCY = {"path": "drive.frequency", "lower": "25 Hz", "upper": "50 Hz"}
AC = {"path": "drive.ac", "lower": "10 V", "upper": "75 V"}
TOLERANCES = [
    {"paths": ["flexures.O.thickness", "flexures.A.thickness", "flexures.B.thickness"],
     "sigma": "0.5 um"},
    {"path": "wing.pitch_hinge.thickness", "sigma": "1 um"},
    {"path": "flexures.O.width", "sigma": "10 um"},
    {"path": "wing.pitch_hinge.width", "sigma": "10 um"},
    {"path": "transmission.initial_flap_angle", "sigma": "2 deg"},
    {"path": "actuator.free_length", "sigma": "0.1 mm"}]


def analysis_of(folder: Path, name: str, analysis: dict, tune: dict | None = None):
    """A tolerance study of LF1203 with that inner analysis: (study, point analysis,
    tolerances, seconds to build it)."""
    settings = {"analysis": analysis, "tolerances": TOLERANCES, "samples": DEVICES,
                "seed": 1, **({"tune": tune} if tune else {})}
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"name": name, "problem": "tolerance", "settings": settings,
                                    "device": str(ROOT / "configs/devices/lf1203.yaml")}))
    clock = time.perf_counter()
    study = load_study(path, KINDS)
    _, point, _, tolerances, correlations = prepared(study)
    return study, point, (tolerances, correlations), time.perf_counter() - clock


def evaluate_all(study, point, devices) -> tuple[float, list, float]:
    """(seconds per device, outcomes, seconds of the nominal device) for the devices,
    each from the nominal device's solution."""
    clock = time.perf_counter()
    nominal = point.evaluate(study.device, {}, None, [])
    nominal_seconds = time.perf_counter() - clock
    assert nominal.ok, nominal.status
    clock = time.perf_counter()
    outcomes = [point.evaluate(study.device_with(overrides, "benchmark"), {}, nominal.warm, [])
                for overrides in devices]
    return (time.perf_counter() - clock) / len(devices), outcomes, nominal_seconds


def main() -> None:
    folder = Path(tempfile.mkdtemp())
    periodic = {"problem": "periodic", "settings": {
        **ORBIT, "drives": [{"dc": "75 V", "ac": "75 V"}], "frequency": "37 Hz"}}
    optimum = {"problem": "optimize", "settings": {
        **ORBIT, "drive": {"dc": "75 V", "ac": "75 V"}, "frequency": "37 Hz",
        "design": [FREQUENCY, AC], "limits": LIMITS,
        "start": {"start": "25 Hz", "stop": "50 Hz", "points": 26}}}
    built = {"orbit": analysis_of(folder, "orbit", periodic),
             "tuned": analysis_of(folder, "tuned", periodic,
                                  {"variables": [FREQUENCY, AC], "limits": LIMITS}),
             "inner_optimize": analysis_of(folder, "optimum", optimum)}
    study, _, (tolerances, correlations), _ = built["orbit"]
    draws = monte_carlo(tolerances, correlations, DEVICES, seed=1)
    units = study.device.parameter_units
    devices = [{path: exact_text(value, units[path][0]) for path, value in values.items()}
               for values in parameter_values(tolerances, draws)]
    seconds, outcomes = {}, {}
    for name, (study_k, point, _, _) in built.items():
        seconds[name], outcomes[name], _ = evaluate_all(study_k, point, devices)
        failed = [o.status for o in outcomes[name] if not o.ok]
        assert not failed, (name, failed)
    tuned = np.array([o.outputs["lift_to_weight"] for o in outcomes["tuned"]])
    optimised = np.array([o.outputs["lift_to_weight"] for o in outcomes["inner_optimize"]])
    print(json.dumps({
        "benchmark": "tuning", "device": "LF1203", "devices": DEVICES,
        "mesh": f"{MESH['intervals']} x {MESH['degree']}",
        "tuned": "drive.frequency 25-50 Hz, drive.ac 10-75 V",
        "seconds_per_device": {k: round(v, 4) for k, v in seconds.items()},
        "tuned_over_orbit": round(seconds["tuned"] / seconds["orbit"], 2),
        "inner_optimize_over_tuned": round(seconds["inner_optimize"] / seconds["tuned"], 2),
        "tuning_iterations_mean": float(np.mean([o.details["tuning_iterations"]
                                                 for o in outcomes["tuned"]])),
        "build_s": {k: round(v[3], 2) for k, v in built.items()},
        "tuned_lift_to_weight_max_relative_difference": float(
            np.max(np.abs(tuned - optimised) / optimised)),
        "tuned_lift_to_weight_mean": float(tuned.mean()),
        "fixed_drive_lift_to_weight_mean": float(np.mean(
            [o.outputs["lift_to_weight"] for o in outcomes["orbit"]]))}))


if __name__ == "__main__":
    main()
