"""The designer's shortcut of App. B.1.3: the amplitude at resonance of the flap alone,
with the quadratic aerodynamic drag replaced by an amplitude-dependent linear damping
(describing function, after Davis), eqs (B.4)-(B.17); and the light-wing pitch-hinge
sizing of App. B.1.4, eqs (B.18)-(B.21).

The single-coordinate flap equation (B.7), phi'' + 2 mu_L phi' + 2 mu_Q |phi'| phi' +
omega_n^2 phi = F_0 sin(omega_n t), takes its coefficients from the device's own model,
linearised at the static equilibrium at V_DC with the pitch held at its equilibrium (the
flap coordinate of (B.4)):
- J_phi = M_phiphi (wing, spar and, in air, added inertia (B.4)-(B.5)); omega_n^2 =
  K_phiphi / J_phi (B.10), K including the actuator through the transmission (B.12);
- mu_L = C_phiphi / (2 J_phi) (B.8): the linear (viscous, vacuum) damping;
- mu_Q: the aerodynamic flap torque of the model at the equilibrium, which at fixed pitch
  is exactly -kappa |phi'| phi' (quasi-steady normal force, (4.30)); kappa is read from
  the torque at two flap rates, and 2 mu_Q = kappa / J_phi (the model's counterpart of
  (B.9), whose printed denominator omits the added inertia and the factor 1/2 of the
  dynamic pressure: not used);
- F_0 = B_phi V_AC / J_phi (B.11), the generalised force per volt of the model.
Then a_p (B.15) is the resonant amplitude (half peak-to-peak) and the equivalent linear
damping rate mu_eq = 8 mu_Q a_p omega_n / (3 pi) (the describing function of |x'| x';
(B.16) prints it without omega_n, which makes its units those of an angle).

For B.1.4, with the wing "extremely light", the pitch hinge balances the normal force's
moment (B.19): k_psi = r_cp,y F_N / psi (B.20), F_N the quasi-steady normal force at the
peak flap rate omega_n a_p (B.18) with the angle of attack that pitch gives (C_N(90 deg -
psi), (4.30)), and the hinge width that gives k_psi (B.21) at the device's hinge thickness
and length. `target_pitch` is the pitch amplitude it is sized for."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from flapopt.problems.settings import DriveSetting, ModelOptions

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.statics import StaticSolver
from flapopt.components import aerodynamics as aero
from flapopt.components import wing as wing_geometry
from flapopt.components.flexure import flexure_width_for_stiffness
from flapopt.device import Device
from flapopt.devices.blade_element import BladeElementAerodynamics
from flapopt.optimize.sweep import PointOutcome
from flapopt.results import Result
from flapopt.schema import ConfigError, PositiveAngle

if TYPE_CHECKING:
    from flapopt.devices.flap_pitch import FlapPitchConfig

NEEDS_DEVICE = True
DEG = math.degrees(1.0)


class Settings(ModelOptions):
    drive: DriveSetting
    """The drive: its DC voltage sets the equilibrium the flap is linearised at, its AC amplitude
    the force F_0 (B.11)."""
    target_pitch: PositiveAngle | None = None


def check(study) -> None:
    from flapopt.problems.settings import check_drives, check_model_options

    check_drives([study.settings.drive], study.device, str(study.path))
    check_model_options(study.settings, study.device, str(study.path))
    model = study.settings.bound(study.device).model
    if "phi" not in model.coordinates:
        raise ConfigError(f"{study.path}: device: the describing function is of the flap "
                          "coordinate phi; the model has none")
    wing = getattr(study.device.config, "wing", None)
    if study.settings.target_pitch is not None and (
            wing is None or wing.pitch_hinge is None or wing.planform is None):
        raise ConfigError(f"{study.path}: settings.target_pitch: sizing a pitch hinge needs "
                          "a device with a wing planform and a pitch hinge")


def flap_coefficients(bound, dc: float) -> dict[str, Any]:
    """J_phi, K_phi, c_phi, kappa (aerodynamic torque -kappa |phi'| phi') and the force
    per volt B_phi of the flap at the equilibrium at V_DC, pitch held."""
    model, p = bound.model, bound.p
    point = StaticSolver(model).solve(dc, p, bound.reference)
    if not point.converged:
        raise ValueError(f"equilibrium at {dc:g} V: {point.status}")
    i = model.coordinates.index("phi")
    system = Linearizer(model).at(point.q, dc, p)
    J, K, c = system.M[i, i], system.K[i, i], system.C[i, i]
    rate = 2 * math.pi * 40.0 * math.radians(20.0)     # a flap rate of the size at stake

    def torque(r: float) -> float:
        qd = np.zeros(model.n)
        qd[i] = r
        forward = np.asarray(model.generalized_force(point.q, qd, dc, p)).ravel()[i]
        backward = np.asarray(model.generalized_force(point.q, -qd, dc, p)).ravel()[i]
        return (forward - backward) / 2          # the odd part: -c r - kappa r |r|

    # -c r - kappa r^2 at r and 2r: kappa from the two
    t1, t2 = torque(rate), torque(2 * rate)
    kappa = -(t2 - 2 * t1) / (2 * rate**2)
    return {"J": float(J), "K": float(K), "c": float(c), "kappa": float(kappa),
            "B": float(np.ravel(system.B)[i]), "q": point.q}


def resonant_amplitude(mu_l: float, mu_q: float, forcing: float, omega: float) -> float:
    """a_p of (B.15); with mu_Q = 0 the linear F_0 / (2 mu_L omega_n)."""
    if mu_q <= 0:
        return forcing / (2 * mu_l * omega)
    return (-3 * mu_l * math.pi + math.sqrt((3 * mu_l * math.pi) ** 2
                                            + 48 * mu_q * forcing * math.pi)) / (16 * mu_q * omega)


class DescribingPoint:
    """The PointAnalysis of a describing-function study."""

    UNUSED_SETTINGS = ()

    def __init__(self, study):
        self.settings = study.settings

    def outputs(self) -> dict[str, str]:
        out = {"natural_frequency_hz": "Hz", "amplitude_deg": "deg", "mu_L_per_s": "1/s",
               "mu_Q_per_rad": "1/rad", "forcing_rad_per_s2": "rad/s^2",
               "equivalent_damping_ratio": "1"}
        if self.settings.target_pitch is not None:
            out.update({"light_wing_pitch_stiffness_uNm": "uN*m",
                        "light_wing_pitch_hinge_width_mm": "mm",
                        "pitch_hinge_stiffness_uNm": "uN*m"})
        return out

    def sensitivity_paths(self, device: Device) -> list[str]:
        return []

    def drive_paths(self) -> list[str]:
        """The flap is driven at its own resonance: only the voltages are set."""
        return ["drive.dc", "drive.ac"]

    def designed_paths(self) -> list[str]:
        return []

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        s = self.settings
        dc, ac = drive.get("drive.dc", s.drive.dc), drive.get("drive.ac", s.drive.ac)
        try:
            flap = flap_coefficients(s.bound(device), dc)
        except ValueError as err:
            return PointOutcome(False, str(err), {})
        omega = math.sqrt(flap["K"] / flap["J"])
        mu_l, mu_q = flap["c"] / (2 * flap["J"]), flap["kappa"] / (2 * flap["J"])
        forcing = flap["B"] * ac / flap["J"]
        amplitude = resonant_amplitude(mu_l, mu_q, abs(forcing), omega)
        mu_eq = 8 * mu_q * amplitude * omega / (3 * math.pi)
        outputs: dict[str, float | None] = {"natural_frequency_hz": omega / (2 * math.pi),
                   "amplitude_deg": amplitude * DEG, "mu_L_per_s": mu_l,
                   "mu_Q_per_rad": mu_q, "forcing_rad_per_s2": forcing,
                   "equivalent_damping_ratio": (mu_l + mu_eq) / omega}
        if s.target_pitch is not None:
            outputs.update(self._light_wing(device, omega * amplitude))
        return PointOutcome(True, "linearised flap", outputs)

    def _light_wing(self, device: Device, rate: float) -> dict[str, float]:
        """k_psi of (B.20) and the hinge width of (B.21) for the target pitch, with the
        model's normal force (4.27) and chordwise centre of pressure (4.25)-(4.26)."""
        d, P = device.derived(), device.parameters
        cfg = cast("FlapPitchConfig", device.config)   # check(): a wing with a pitch hinge
        psi = self.settings.target_pitch
        alpha = aero.geometric_angle_of_attack(psi)
        c_n = BladeElementAerodynamics(cfg.aerodynamics).normal_force_coefficient(P, alpha)
        force = aero.normal_force(rate, c_n, P["environment.air_density"], d["wing.mean_chord"],
                                  d["wing.span"], d["wing.flap_second_moment"])
        arm = wing_geometry.center_of_pressure_from_moments(
            d["wing.mean_chord"], d["wing.chordwise_cp_offset"], d["wing.chordwise_cp_spread"],
            alpha)
        stiffness = abs(arm * force) / psi
        hinge = cfg.wing.pitch_hinge
        assert hinge is not None   # check(): target_pitch needs a pitch hinge
        width = flexure_width_for_stiffness(
            stiffness, hinge.thickness, hinge.length,
            P[f"materials.{hinge.material}.youngs_modulus"],
            P["flexure_model.characteristic_radius_factor"],
            P["flexure_model.stiffness_coefficient"])
        return {"light_wing_pitch_stiffness_uNm": stiffness * 1e6,
                "light_wing_pitch_hinge_width_mm": width * 1e3,
                "pitch_hinge_stiffness_uNm": d["wing.pitch_hinge.stiffness"] * 1e6}


@dataclass(frozen=True)
class DescribingSolution:
    """What a describing study computed: the describing-function analysis of the device's
    flap at its resonance."""

    outcome: PointOutcome
    """The DescribingPoint's outcome: ok, status and outputs (display units)."""


def solve(study) -> DescribingSolution:
    """The describing-function analysis of the device."""
    return DescribingSolution(DescribingPoint(study).evaluate(study.device, {}, None, []))


def report(study, solution: DescribingSolution) -> Result:
    """The summary (failed when the analysis failed)."""
    outcome = solution.outcome
    summary = {"study": study.name, "device": study.device.config.name,
               "problem": "describing", "ok": outcome.ok, "status": outcome.status,
               **outcome.outputs}
    result = Result(summary)
    return result if outcome.ok else result.failed(outcome.status)


def headline(summary: dict) -> list[str]:
    if not summary.get("ok"):
        return [summary.get("status", "failed")]
    return [f"resonant flap amplitude {summary['amplitude_deg']:.2f} deg at "
            f"{summary['natural_frequency_hz']:.2f} Hz (damping ratio "
            f"{summary['equivalent_damping_ratio']:.3f})"]
