"""The Appendix B and Sec. 5.1.2 design-study pieces against closed forms: the 90 deg
stroke rule for the flexure lengths, the slider-rocker with r4 = 0 (a triangle: the law of
cosines), the free-displacement swing as the limit of a stiff actuator, the describing
function against the exact linear resonance and the collocation orbit, and the
rectangular wing's mass, inertias and scaling."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from flapopt.problems import KINDS
from flapopt.problems.describing import resonant_amplitude
from flapopt.problems.point_coordinates import device_point
from flapopt.problems.sweep import prepared

from flapopt.config import load_device
from flapopt.device import Device
from flapopt.devices.lionfly.flexure_lengths import flexure_lengths_for_stroke, hinge_deflections
from flapopt.schema import ConfigError
from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
APPENDIX_B = ROOT / "configs" / "devices" / "appendix_b.yaml"


def device(path: Path = APPENDIX_B, **overrides) -> Device:
    from flapopt.config import load_device_with_overrides

    return Device.from_config(load_device_with_overrides(path, overrides, "test"))


def test_flexure_lengths_follow_the_90_degree_rule():
    """The device file's L_O, L_A, L_B are the rule's (to the 0.1 um written); and each
    hinge's yield angle (3.1) is its largest bending over phi_0 +- 45 deg."""
    d = device()
    cfg, P = d.config, d.parameters
    E, sigma = P["materials.SUEX.youngs_modulus"], 86e6
    gamma = P["flexure_model.characteristic_radius_factor"]
    lengths = flexure_lengths_for_stroke(
        P["transmission.coupler_link_length"], P["transmission.crank_length"],
        P["transmission.vertical_offset"], 25e-6, E, sigma, gamma, math.radians(45),
        math.radians(45))
    for hinge in "OAB":
        assert getattr(cfg.flexures, hinge).length == pytest.approx(lengths[hinge], abs=1e-7)
    phi = np.linspace(0.0, math.pi / 2, 4001)
    bending = hinge_deflections(phi, P["transmission.coupler_link_length"],
                                P["transmission.crank_length"],
                                P["transmission.vertical_offset"], lengths, gamma,
                                math.radians(45))
    for hinge in "OAB":
        allowed = 2 * sigma * lengths[hinge] / (E * 25e-6)
        assert np.max(np.abs(bending[hinge])) == pytest.approx(allowed, rel=1e-6)
    assert lengths["O"] == pytest.approx(math.radians(45) * E * 25e-6 / (2 * sigma))


def test_zero_crank_and_offset_are_accepted_and_a_lengthless_rocker_is_refused():
    d = device(**{"transmission.crank_length": "0 mm", "transmission.vertical_offset": "0 mm"})
    assert d.derived()["transmission.r2"] > 0
    with pytest.raises(ConfigError, match="transmission.crank_length"):
        device(**{"transmission.crank_length": "0 mm", "flexures.A.length": "3 mm"})
    with pytest.raises(ConfigError, match="crank_length"):
        device(**{"transmission.crank_length": "-0.1 mm"})


def kinematics_study(tmp_path: Path, overrides: dict, stroke: str = "100 um"):
    path = tmp_path / "kin.yaml"
    path.write_text(yaml.safe_dump({
        "name": "kin", "device": str(APPENDIX_B), "device_overrides": overrides,
        "problem": "sweep", "settings": {
            "over": [{"path": "transmission.crank_length", "values": ["0.5 mm"]}],
            "analysis": {"problem": "kinematics", "settings": {"stroke": stroke,
                                                                "flap_center": "45 deg"}},
            "sensitivities": ["transmission.crank_length", "transmission.coupler_link_length"]}}))
    study = load_study(path, KINDS)
    return study, prepared(study)[1]


def test_kinematics_with_zero_offset_is_the_law_of_cosines(tmp_path):
    """With r4 = 0 the slider moves on the line through O: cos(pi - phi) =
    (r2^2 + r1^2 - r3^2) / (2 r1 r2); the flap swing over x_ref +- 100 um."""
    study, analysis = kinematics_study(tmp_path, {"transmission.vertical_offset": "0 mm"})
    d, drive = device_point(study, "t")({"transmission.crank_length": 0.5e-3})
    outcome = analysis.evaluate(d, drive, None, [])
    assert outcome.ok, outcome.status
    D = d.derived()
    r1_0, r2, r3 = D["transmission.r1_0"], D["transmission.r2"], D["transmission.r3"]
    # x_ref from the same triangle at phi = 45 deg: r1 = r2 cos(pi - phi) + sqrt(...)
    phi0 = math.radians(45)
    r1_ref = -r2 * math.cos(phi0) + math.sqrt(r3**2 - (r2 * math.sin(phi0)) ** 2)
    assert outcome.outputs["x_ref_um"] == pytest.approx((r1_ref - r1_0) * 1e6, rel=1e-9)

    def phi(r1):
        return math.pi - math.acos((r2**2 + r1**2 - r3**2) / (2 * r1 * r2))

    swing = abs(phi(r1_ref + 100e-6) - phi(r1_ref - 100e-6))
    assert outcome.outputs["phi_pp_deg"] == pytest.approx(math.degrees(swing), rel=1e-9)
    assert outcome.outputs["toggle_flap_angle_deg"] == pytest.approx(0.0, abs=1e-12)


def test_kinematics_sensitivities_and_dead_point(tmp_path):
    study, analysis = kinematics_study(tmp_path, {})
    device_at = device_point(study, "t")
    wanted = ["transmission.crank_length", "transmission.coupler_link_length"]
    d, drive = device_at({"transmission.crank_length": 0.5e-3})
    base = analysis.evaluate(d, drive, None, wanted)
    for path in wanted:
        h = 1e-7
        value = d.parameters[path]
        up = analysis.evaluate(device_at({"transmission.crank_length": 0.5e-3, path: value + h})[0],
                               {}, None, [])
        down = analysis.evaluate(device_at({"transmission.crank_length": 0.5e-3,
                                            path: value - h})[0], {}, None, [])
        for name in ("phi_pp_deg", "x_ref_um", "harmonic_distortion"):
            fd = (up.outputs[name] - down.outputs[name]) / (2 * h)
            assert base.sensitivities[name][path] == pytest.approx(fd, rel=1e-5), (name, path)
    # a stroke past x_ref crosses the dead point: a failed point, not a number
    long, long_analysis = kinematics_study(tmp_path, {}, stroke="2 mm")
    d, drive = device_point(long, "t")({"transmission.crank_length": 0.5e-3})
    outcome = long_analysis.evaluate(d, drive, None, [])
    assert not outcome.ok and ("dead point" in outcome.status or "no real" in outcome.status)


def static_point(tmp_path: Path, width: str):
    path = tmp_path / "static.yaml"
    path.write_text(yaml.safe_dump({
        "name": "static", "device": str(APPENDIX_B), "problem": "sweep", "settings": {
            "over": [{"path": "actuator.width", "values": [width]}],
            "analysis": {"problem": "static", "settings": {
                "voltage": {"start": "-150 V", "stop": "150 V", "step": "150 V"}}}}}))
    study = load_study(path, KINDS)
    return study, prepared(study)[1]


def test_free_displacement_swing_is_the_stiff_actuator_limit(tmp_path):
    """The swing of the free bimorph displacement through (4.2) equals the kinematics
    of a prescribed stroke of that size, and the solved swing approaches it as the
    actuator gets wide (stiff and strong, the flexures negligible) - never exceeding it."""
    study, analysis = static_point(tmp_path, "2 mm")
    device_at = device_point(study, "t")
    swings = []
    for width in (2e-3, 20e-3, 2.0):
        d, _ = device_at({"actuator.width": width})
        outcome = analysis.evaluate(d, {}, None, [])
        assert outcome.ok
        swings.append((outcome.outputs["phi_pp_deg"], outcome.outputs["phi_pp_free_deg"]))
    free = swings[0][1]
    assert all(free == pytest.approx(f, rel=1e-12) for _, f in swings)   # width-independent
    assert swings[0][0] < swings[1][0] < swings[2][0] <= free
    assert swings[2][0] == pytest.approx(free, rel=0.01)
    d, _ = device_at({"actuator.width": 2e-3})
    stroke = d.derived()["actuator.free_displacement_gain"] * 150
    kin_study, kin = kinematics_study(tmp_path, {}, stroke=f"{stroke * 1e6!r} um")
    kd, _ = device_point(kin_study, "t")({"transmission.crank_length": 0.5e-3})
    assert kin.evaluate(kd, {}, None, []).outputs["phi_pp_deg"] == pytest.approx(abs(free),
                                                                                   rel=1e-9)


def test_describing_function_amplitude_solves_the_harmonic_balance():
    """(B.15) is the positive root of (16 / 3 pi) mu_Q w^2 a^2 + 2 mu_L w a - F_0 = 0."""
    for mu_l, mu_q, forcing, omega in ((1.5, 0.4, 3000.0, 250.0), (0.2, 2.0, 1e4, 100.0)):
        roots = np.roots([16 / (3 * math.pi) * mu_q * omega**2, 2 * mu_l * omega, -forcing])
        assert resonant_amplitude(mu_l, mu_q, forcing, omega) == pytest.approx(
            max(roots.real), rel=1e-12)
    assert resonant_amplitude(2.0, 0.0, 100.0, 50.0) == pytest.approx(100 / (2 * 2 * 50))


@pytest.mark.parametrize("environment, drives, tolerance", [
    ("vacuum", ["2 V", "8 V"], 1e-3),     # linear: the describing function is exact
    ("air", ["25 V", "75 V"], 0.02)])     # the shortcut within 2 % (measured 0.4-1.4 %)
def test_describing_function_against_collocation(tmp_path, environment, drives, tolerance):
    study = yaml.safe_load((ROOT / "configs" / "studies" / "appendix_b3_air.yaml").read_text())
    study["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    settings = study["settings"]
    settings["over"][0]["values"] = drives
    for analysis in settings["analysis"]:
        analysis["settings"]["environment"] = environment
    settings["analysis"][0]["settings"]["frequency"] = {"start": "35 Hz", "stop": "45 Hz",
                                                        "points": 41}
    path = tmp_path / "df.yaml"
    path.write_text(yaml.safe_dump(study))
    loaded = load_study(path, KINDS)
    _, analysis, axes, _, _ = prepared(loaded)
    for value in axes[0].values:
        outcome = analysis.evaluate(loaded.device, {"drive.ac": value}, None, [])
        assert outcome.ok, outcome.status
        orbit = outcome.outputs["flap_amplitude_at_resonance_deg"]
        assert outcome.outputs["amplitude_deg"] == pytest.approx(orbit, rel=tolerance)


def test_rectangular_wing_mass_inertia_and_scaling():
    """A uniform rectangle of span R, chord c = R / AR, thickness t, about its root corner:
    m = rho t R c, J_yy = rho t c R^3 / 3, J_xx = rho t R c^3 / 3, J_xy = -rho t R^2 c^2 / 4;
    at constant AR, doubling R scales the wing's inertias by 16 (5.1), and the air's - the
    added inertia (air mass ~ rho_air c^2 per span) and the flap's aerodynamic coefficient
    F_N r_cp,x / phi'^2 (5.3) - by 32."""
    path = ROOT / "configs" / "devices" / "lf1203_rectangular.yaml"
    at_root = {"wing.root_offset_x": "0 mm", "wing.root_offset_y": "0 mm"}
    small = device(path, **at_root)
    large = device(path, **at_root, **{"wing.planform.span": "40.2 mm"})
    rho, t = 1190.0, 40e-6
    R, AR = 20.1e-3, 3.457
    c = R / AR
    D = small.derived()
    assert D["wing.mass"] == pytest.approx(rho * t * R * c, rel=1e-12)
    assert D["wing.inertia_yy"] == pytest.approx(rho * t * c * R**3 / 3, rel=1e-12)
    assert D["wing.inertia_xx"] == pytest.approx(rho * t * R * c**3 / 3, rel=1e-12)
    assert D["wing.inertia_xy"] == pytest.approx(-rho * t * R**2 * c**2 / 4, rel=1e-12)
    L = large.derived()
    for key in ("wing.inertia_yy", "wing.inertia_xx", "wing.inertia_xy"):
        assert L[key] / D[key] == pytest.approx(16.0, rel=1e-12), key
    assert L["wing.added_inertia_yy"] / D["wing.added_inertia_yy"] == pytest.approx(32.0)

    def flap_coefficient(d):
        return (d["wing.mean_chord"] * d["wing.span"] ** 3 * d["wing.flap_second_moment"]
                * d["wing.center_of_pressure_x"])
    assert flap_coefficient(L) / flap_coefficient(D) == pytest.approx(32.0, rel=1e-12)
    thick = device(path, **at_root, **{"wing.mass_properties.thickness": "80 um"})
    assert thick.derived()["wing.inertia_yy"] / D["wing.inertia_yy"] == pytest.approx(2.0)


def test_rectangle_needs_one_chord():
    from flapopt.devices.shared_schema import RectangularPlanform

    with pytest.raises(ValueError, match="either mean_chord or aspect_ratio"):
        RectangularPlanform(kind="rectangle", span="20 mm", mean_chord="5 mm", aspect_ratio=4.0)
    with pytest.raises(ValueError, match="either mean_chord or aspect_ratio"):
        RectangularPlanform(kind="rectangle", span="20 mm")
    assert load_device(ROOT / "configs" / "devices" / "lf1203_rectangular.yaml")


def test_actuator_mass_from_its_layers():
    """The LF1203 bimorph (2 mm x 16 mm part, Sec. 4.3: 13.84 mm free + 2.16 mm clamped,
    2 x 135 um PZT-5H at 7500 kg/m^3 on 115 um shim at 1600 kg/m^3) has 70.69 mg of layers;
    11.00 mg more (electrodes, bond, leads) make the measured 81.69 mg. The weight then
    follows the actuator's size and thicknesses, with exact derivatives."""
    import casadi as ca

    from flapopt.device import derive

    lf1203 = ROOT / "configs" / "devices" / "lf1203.yaml"
    layered = device(lf1203, **{"actuator.mass": None, "actuator.clamped_length": "2.16 mm",
                                "actuator.extra_mass": "11.0 mg"})
    layers = 2e-3 * 16e-3 * (2 * 7500 * 135e-6 + 1600 * 115e-6)
    assert layers == pytest.approx(70.69e-6, abs=0.01e-6)
    assert layered.derived()["mass.actuator"] == pytest.approx(layers + 11.0e-6, rel=1e-12)
    assert layered.derived()["mass.actuator"] == pytest.approx(
        device(lf1203).derived()["mass.actuator"], abs=0.01e-6)
    names = layered.parameter_space.names
    p = ca.SX.sym("p", len(names))
    weight = derive(layered.config, {n: p[i] for i, n in enumerate(names)})["weight"]
    gradient = ca.Function("w", [p], [ca.gradient(weight, p)])(
        layered.parameter_space.vector())
    base = layered.derived()["weight"]
    for path in ("actuator.width", "actuator.free_length", "actuator.piezo_thickness",
                 "actuator.shim_thickness"):
        value = layered.parameters[path]
        h = 1e-6 * value
        up = device(lf1203, **{"actuator.mass": None, "actuator.clamped_length": "2.16 mm",
                               "actuator.extra_mass": "11.0 mg", path: f"{value + h!r} m"})
        down = device(lf1203, **{"actuator.mass": None, "actuator.clamped_length": "2.16 mm",
                                 "actuator.extra_mass": "11.0 mg", path: f"{value - h!r} m"})
        fd = (up.derived()["weight"] - down.derived()["weight"]) / (2 * h)
        assert float(gradient[names.index(path)]) == pytest.approx(fd, rel=1e-6), path
        assert fd > 0 and base > 0
    with pytest.raises(ConfigError, match="either mass"):
        device(lf1203, **{"actuator.clamped_length": "2.16 mm"})
