"""An orbit and its Bode plot: LF1203's periodic steady state at one drive and frequency,
then the linear frequency response of the same device about its equilibrium.

    python examples/orbit_and_bode.py [OUTPUT_FOLDER]

Everything comes from `import flapopt as fo`; values go in with units (strings or pint
Quantities) and come out in SI, or in the units asked for."""

import sys
from pathlib import Path

import flapopt as fo

here = Path(__file__).resolve().parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else here / "output"
out.mkdir(parents=True, exist_ok=True)

# the device file, with the pitch hinge widened a little (dotted path, a pint Quantity)
device = fo.load_device(here.parent / "configs" / "devices" / "lf1203.yaml",
                        {"wing.pitch_hinge.width": fo.ureg.Quantity(1.8, "mm")})
print(f"{device.config.name}: weight {device.derived()['weight'] * 1e6:.1f} uN")

# one orbit at 75 VDC / 75 VAC, 37 Hz, the dissertation's linearised transmission
orbit = fo.periodic(device, drive={"dc": "75 V", "ac": "75 V"}, frequency="37 Hz",
                    kinematics="linearised")
print(orbit)
lift = orbit.get("mean_lift", units="uN")[0]
phase = orbit.get("phase", units="deg")[0]
print(f"mean lift {lift:.3f} uN, pitch lags flap by {phase:.1f} deg, "
      f"stable: {bool(orbit.points['stable'][0])}")
trace = orbit.trace()                     # one period: time, flap, pitch, lift, ...
print(trace[["time [ms]", "phi [deg]", "psi [deg]", "lift [uN]"]].describe().loc[["min", "max"]])
orbit.plot().savefig(out / "orbit_trace.png")

# the linear frequency response about the 75 V equilibrium, in air
bode = fo.freqresp(device, environments=["air"], dc_voltage="75 V", amplitude="1 V",
                   frequency={"start": "10 Hz", "stop": "100 Hz", "points": 361},
                   kinematics="linearised")
flap = bode.bode("phi", "air")
peak = flap.loc[flap["air_phi_magnitude [deg/V]"].idxmax()]
print(f"flap resonance near {peak['frequency [Hz]']:.1f} Hz, "
      f"{peak['air_phi_magnitude [deg/V]']:.2f} deg/V")
bode.plot().savefig(out / "bode.png")
print(f"figures in {out}")
