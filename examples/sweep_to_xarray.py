"""A sweep loaded into xarray: LF1203's orbit at 75 VDC / 75 VAC, 37 Hz, over the pitch
hinge's width, with the exact derivative of every output along the sweep.

    python examples/sweep_to_xarray.py [OUTPUT_FOLDER]

The grid comes back as an xarray Dataset (one dimension per swept path, units in each
variable's attributes), the points as a pandas DataFrame."""

import sys
from pathlib import Path

import flapopt as fo

here = Path(__file__).resolve().parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else here / "output"
out.mkdir(parents=True, exist_ok=True)

sweep = fo.sweep(
    here.parent / "configs" / "devices" / "lf1203.yaml",
    name="pitch_hinge_width",
    over=[{"path": "wing.pitch_hinge.width", "start": "1 mm", "stop": "6 mm", "num": 6,
           "spacing": "log"}],
    analysis=[{"problem": "periodic", "settings": {
        "kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
        "frequency": "37 Hz", "mesh": {"intervals": 24}}}],
    outputs=["psi_pp_deg", "phase_deg", "mean_lift_uN"],
    sensitivities=["wing.pitch_hinge.width"])
print(sweep)

grid = sweep.to_xarray()
print(grid)
width = grid["wing.pitch_hinge.width"]
best = grid["mean_lift_uN"].idxmax().item()
print(f"most lift at a {best * 1e3:.2f} mm hinge: "
      f"{grid['mean_lift_uN'].max().item():.3f} {grid['mean_lift_uN'].attrs.get('units', '')}")
print(grid["mean_lift_uN"].to_series().rename(lambda w: f"{w * 1e3:.2f} mm"))
print(sweep.to_pandas()[["wing.pitch_hinge.width [m]", "psi_pp [deg]",
                         "mean_lift [uN]"]])
sweep.plot().savefig(out / "sweep.png")
