"""Derived quantities of a LionFly device from its flat parameters (floats or CasADi
symbols): flexure stiffnesses (4.7) and limits (3.1, 3.2), the bimorph's stiffness and
gains (3.5-3.7), the slider-rocker geometry (4.1-4.5), the wing's planform integrals,
masses and inertias (4.24-4.40), and the mass budget."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from flapopt.components import bimorph, flexure, slider_rocker, wing
from flapopt.devices.lionfly.schema import GivenAddedInertia, GivenWingMass, LionFlyConfig
from flapopt.mathops import Scalar

#: SI unit and display unit of each derived quantity
DERIVED_UNITS: dict[str, tuple[str, str]] = {
    "actuator.bending_stiffness": ("N*m^2", "N*m^2"),
    "actuator.stiffness": ("N/m", "N/m"),
    "actuator.force_gain": ("N/V", "uN/V"),
    "actuator.free_displacement_gain": ("m/V", "um/kV"),
    "actuator.equivalent_mass": ("kg", "mg"),
    "transmission.r1_0": ("m", "mm"),
    "transmission.r2": ("m", "mm"),
    "transmission.r3": ("m", "mm"),
    "transmission.r4": ("m", "mm"),
    "transmission.assembly_margin": ("m", "um"),
    "transmission.toggle_flap_angle": ("rad", "deg"),
    "transmission.x_eq": ("m", "um"),
    "transmission.amplification": ("rad/m", "rad/m"),
    "wing.span": ("m", "mm"),
    "wing.mean_chord": ("m", "mm"),
    "wing.area": ("m^2", "mm^2"),
    "wing.center_of_pressure_x": ("m", "mm"),
    "wing.flap_second_moment": ("", ""),
    "wing.rotational_damping_arm": ("", ""),
    "wing.chordwise_cp_offset": ("", ""),
    "wing.chordwise_cp_spread": ("", ""),
    "wing.mass": ("kg", "mg"),
    "wing.inertia_yy": ("kg*m^2", "mg*mm^2"),
    "wing.inertia_xy": ("kg*m^2", "mg*mm^2"),
    "wing.inertia_xx": ("kg*m^2", "mg*mm^2"),
    "wing.added_inertia_yy": ("kg*m^2", "mg*mm^2"),
    "wing.added_inertia_xy": ("kg*m^2", "mg*mm^2"),
    "wing.added_inertia_xx": ("kg*m^2", "mg*mm^2"),
    "wing.hinge_stiffness": ("N*m", "uN*m"),
    "wing.hinge_max_angle": ("rad", "deg"),
    "mass.actuator": ("kg", "mg"),
    "mass.mechanism": ("kg", "mg"),
    "mass.wing": ("kg", "mg"),
    "mass.spar": ("kg", "mg"),
    "mass.payload": ("kg", "mg"),
    "mass.total": ("kg", "mg"),
    "weight": ("N", "uN"),
}
for _hinge in "OAB":
    DERIVED_UNITS[f"flexure.{_hinge}.stiffness"] = ("N*m", "uN*m")
    DERIVED_UNITS[f"flexure.{_hinge}.max_angle"] = ("rad", "deg")
    DERIVED_UNITS[f"flexure.{_hinge}.buckling_load"] = ("N", "mN")



def planform_of(cfg: LionFlyConfig) -> wing.Planform | None:
    """The wing planform of a config (numeric data, not a design parameter)."""
    spec = cfg.wing.planform
    if spec is None:
        return None
    if spec.kind == "rectangle":
        return wing.rectangular_planform()
    planform, _, _ = wing.planform_from_table(
        np.array(spec.radius), np.array(spec.chord), np.array(spec.leading_edge)
    )
    return planform


def _span_and_chord(cfg: LionFlyConfig, p: Mapping[str, Scalar]) -> tuple[Scalar, Scalar]:
    spec = cfg.wing.planform
    if spec.kind == "rectangle":
        return p["wing.planform.span"], p["wing.planform.mean_chord"]
    _, span, mean_chord = wing.planform_from_table(
        np.array(spec.radius), np.array(spec.chord), np.array(spec.leading_edge)
    )
    return span, mean_chord


def _material(p: Mapping[str, Scalar], name: str, prop: str) -> Scalar:
    return p[f"materials.{name}.{prop}"]


def _flexure_quantities(
    p: Mapping[str, Scalar], prefix: str, material: str, gamma: Scalar, k_theta: Scalar
) -> dict[str, Scalar]:
    E = _material(p, material, "youngs_modulus")
    L, t, w = (p[f"{prefix}.{k}"] for k in ("length", "thickness", "width"))
    out = {
        "stiffness": flexure.flexure_stiffness(w, t, L, E, gamma, k_theta),
        "buckling_load": flexure.critical_buckling_load(w, t, L, E),
    }
    yield_key = f"materials.{material}.yield_strength"
    if yield_key in p:
        out["max_angle"] = flexure.max_bending_angle(L, t, E, p[yield_key])
    return out


def derive_lionfly(cfg: LionFlyConfig, p: Mapping[str, Scalar]) -> dict[str, Scalar]:
    """Derived quantities of a LionFly device from its parameters."""
    out: dict[str, Scalar] = {}
    gamma = p["flexure_model.characteristic_radius_factor"]
    k_theta = p["flexure_model.stiffness_coefficient"]

    for hinge in "OAB":
        material = getattr(cfg.flexures, hinge).material
        for key, value in _flexure_quantities(
            p, f"flexures.{hinge}", material, gamma, k_theta
        ).items():
            out[f"flexure.{hinge}.{key}"] = value

    act = cfg.actuator
    E_p = _material(p, act.piezo_material, "youngs_modulus")
    E_m = _material(p, act.shim_material, "youngs_modulus")
    t_p, t_m = p["actuator.piezo_thickness"], p["actuator.shim_thickness"]
    L_act = p["actuator.free_length"]
    EI = bimorph.effective_bending_stiffness(p["actuator.width"], t_p, t_m, E_p, E_m)
    out["actuator.bending_stiffness"] = EI
    out["actuator.stiffness"] = bimorph.actuator_stiffness(EI, L_act)
    out["actuator.force_gain"] = bimorph.blocking_force_gain(
        EI, L_act, t_p, t_m, E_p, E_m, p["actuator.d31"]
    )
    out["actuator.free_displacement_gain"] = out["actuator.force_gain"] / out["actuator.stiffness"]
    out["actuator.equivalent_mass"] = bimorph.equivalent_moving_mass(p["actuator.mass"])

    r2 = slider_rocker.rocker_length(
        p["transmission.crank_length"], p["flexures.O.length"], p["flexures.A.length"], gamma
    )
    r3 = slider_rocker.coupler_length(
        p["transmission.coupler_link_length"], p["flexures.A.length"], p["flexures.B.length"],
        gamma,
    )
    r4 = p["transmission.vertical_offset"]
    r1_0 = slider_rocker.toggle_slider_position(r2, r3, r4)
    out.update({
        "transmission.r1_0": r1_0,
        "transmission.r2": r2,
        "transmission.r3": r3,
        "transmission.r4": r4,
        "transmission.assembly_margin": slider_rocker.assembly_margin(
            p["transmission.coupler_link_length"], p["transmission.crank_length"], r4,
            p["flexures.O.length"], p["flexures.A.length"], p["flexures.B.length"], gamma,
        ),
        "transmission.toggle_flap_angle": slider_rocker.toggle_flap_angle(r1_0, r4),
    })
    if cfg.transmission.reference == "operating":
        phi0 = p["transmission.initial_flap_angle"]
        x_eq = slider_rocker.actuator_position(phi0, r1_0, r2, r3, r4)
        out["transmission.x_eq"] = x_eq
        out["transmission.amplification"] = slider_rocker.amplification(phi0, x_eq, r1_0, r2, r4)

    out.update(_wing_quantities(cfg, p, gamma, k_theta))

    masses = {
        "mass.actuator": p["actuator.mass"],
        "mass.mechanism": p["transmission.mass"],
        "mass.wing": out["wing.mass"],
        "mass.spar": p.get("wing.spar.mass", 0.0),
        "mass.payload": p["payload_mass"],
    }
    out.update(masses)
    out["mass.total"] = sum(masses.values())
    out["weight"] = out["mass.total"] * p["environment.gravity"]
    return out


def _wing_quantities(
    cfg: LionFlyConfig, p: Mapping[str, Scalar], gamma: Scalar, k_theta: Scalar
) -> dict[str, Scalar]:
    spec = cfg.wing
    out: dict[str, Scalar] = {}
    planform = planform_of(cfg)
    x_r, y_r = p["wing.root_offset_x"], p["wing.root_offset_y"]
    if planform is not None:
        span, mean_chord = _span_and_chord(cfg, p)
        out["wing.span"] = span
        out["wing.mean_chord"] = mean_chord
        out["wing.area"] = span * mean_chord
        out["wing.flap_second_moment"] = wing.flap_second_moment(planform, x_r, span)
        out["wing.center_of_pressure_x"] = wing.spanwise_center_of_pressure(planform, span, x_r)
        out["wing.rotational_damping_arm"] = wing.rotational_damping_arm(planform, mean_chord, y_r)
        out["wing.chordwise_cp_offset"], out["wing.chordwise_cp_spread"] = (
            wing.chordwise_pressure_moments(planform, span, mean_chord, x_r, y_r))

    mp = spec.mass_properties
    if isinstance(mp, GivenWingMass):
        out["wing.mass"] = p["wing.mass_properties.mass"]
        out["wing.inertia_yy"] = p["wing.mass_properties.inertia_yy"]
        out["wing.inertia_xy"] = p["wing.mass_properties.inertia_xy"]
        if mp.inertia_xx is not None:
            out["wing.inertia_xx"] = p["wing.mass_properties.inertia_xx"]
    else:
        sigma = wing.areal_density(
            p["wing.mass_properties.membrane_thickness"],
            _material(p, mp.membrane_material, "density"),
            p["wing.mass_properties.vein_thickness"],
            _material(p, mp.vein_material, "density"),
            p["wing.mass_properties.vein_area_fraction"],
        )
        m, j_yy, j_xy, j_xx = wing.wing_mass_properties(
            planform, out["wing.span"], out["wing.mean_chord"], x_r, y_r, sigma
        )
        out.update({"wing.mass": m, "wing.inertia_yy": j_yy, "wing.inertia_xy": j_xy,
                    "wing.inertia_xx": j_xx})

    if isinstance(spec.added_inertia, GivenAddedInertia):
        out["wing.added_inertia_yy"] = p["wing.added_inertia.inertia_yy"]
        out["wing.added_inertia_xy"] = p["wing.added_inertia.inertia_xy"]
        if spec.added_inertia.inertia_xx is not None:
            out["wing.added_inertia_xx"] = p["wing.added_inertia.inertia_xx"]
    else:
        j_yy, j_xy, j_xx = wing.added_inertias(
            planform, out["wing.span"], out["wing.mean_chord"], x_r, y_r,
            p["environment.air_density"],
        )
        out.update({"wing.added_inertia_yy": j_yy, "wing.added_inertia_xy": j_xy,
                    "wing.added_inertia_xx": j_xx})

    if spec.pitch_hinge is not None:
        hinge = _flexure_quantities(p, "wing.pitch_hinge", spec.pitch_hinge.material, gamma,
                                    k_theta)
        out["wing.hinge_stiffness"] = hinge["stiffness"]
        if "max_angle" in hinge:
            out["wing.hinge_max_angle"] = hinge["max_angle"]
    return out
