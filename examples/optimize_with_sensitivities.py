"""An optimisation with its sensitivities: LF1203's pitch-hinge thickness, crank length
and drive frequency chosen for the most lift per weight at 75 VDC / 75 VAC, under the
yield, buckling and flap-angle limits and the SUEX process's thicknesses; then how the
optimum moves with the device's parameters.

    python examples/optimize_with_sensitivities.py [OUTPUT_FOLDER]

The same settings a study file's `settings:` would hold, as keywords; the NLP, its limits
and its process rules are the ones `flapopt run` builds for that file."""

import sys
from pathlib import Path

import flapopt as fo

here = Path(__file__).resolve().parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else here / "output"
out.mkdir(parents=True, exist_ok=True)

device = fo.load_device(here.parent / "configs" / "devices" / "lf1203.yaml")
design = fo.optimize_design(
    device, name="lf1203_pitch_hinge",
    kinematics="linearised",
    drive={"dc": "75 V", "ac": "75 V"},
    frequency="37 Hz",
    objective="lift_per_weight",
    design=[
        {"path": "wing.pitch_hinge.thickness", "lower": "20 um", "upper": "75 um",
         "transform": "log"},
        {"path": "transmission.crank_length", "lower": "0.3 mm", "upper": "2.6 mm"},
        {"path": "drive.frequency", "lower": "20 Hz", "upper": "120 Hz"},
    ],
    limits={"yield_safety_factor": 1.5, "max_flap_pp": "90 deg", "max_pitch": "60 deg",
            "buckling": {"safety_factor": 1.5, "end_condition": "fixed-fixed"},
            "toggle_margin": "5 deg"},
    mesh={"intervals": 24, "degree": 4},
    start={"start": "20 Hz", "stop": "120 Hz", "points": 51},
    multistart={"starts": 2, "seed": 1},
    sensitivities=True,                   # of the optimal objective, exact
    out=out / "lf1203_pitch_hinge")       # also written as a result folder
print(design)

optimum = design.optimum                 # SI
print(f"pitch hinge {optimum['wing.pitch_hinge.thickness'] * 1e6:.1f} um, crank "
      f"{optimum['transmission.crank_length'] * 1e3:.2f} mm, at "
      f"{optimum['drive.frequency']:.2f} Hz: lift/weight {design.get('lift_to_weight'):.4f} "
      f"(initially {design.get('initial.lift_to_weight'):.4f})")
print(design.design)                      # lower, initial, optimal, upper of each variable

# how the optimal lift per weight moves with each parameter (envelope theorem), ranked
ranked = design.sensitivities.sort_values("elasticity", key=abs, ascending=False)
print(ranked.head(8).to_string(index=False))

# the optimum is a device file: load it and run it again
optimal = design.device()
check = fo.periodic(optimal, drive={"dc": "75 V", "ac": "75 V"},
                    frequency=f"{optimum['drive.frequency']!r} Hz", kinematics="linearised",
                    mesh={"intervals": 24})
print(f"the optimal device re-solved: mean lift {check.get('mean_lift', units='uN')[0]:.4f} uN")
design.plot().savefig(out / "optimum_orbit.png")
