"""Derived quantities of the parts that device families share (floats or CasADi
symbols): a flexure hinge's stiffness (4.7), allowed angle (3.1) and buckling load
(3.2); the wing's planform integrals, masses, inertias and added inertias (4.24-4.40) and
its pitch hinge."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from flapopt.components import flexure, wing
from flapopt.devices.shared_schema import GivenAddedInertia, GivenWingMass, UniformWingMass
from flapopt.mathops import Scalar


def planform_of(cfg: Any) -> wing.Planform | None:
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


def span_and_chord(cfg: Any, p: Mapping[str, Scalar]) -> tuple[Scalar, Scalar]:
    spec = cfg.wing.planform
    if spec.kind == "rectangle":
        span = p["wing.planform.span"]
        if spec.aspect_ratio is not None:
            return span, span / p["wing.planform.aspect_ratio"]
        return span, p["wing.planform.mean_chord"]
    _, span, mean_chord = table_span_and_chord(cfg)
    return span * p["wing.planform.span_scale"], mean_chord * p["wing.planform.chord_scale"]


def table_span_and_chord(cfg: Any) -> tuple[wing.Planform, float, float]:
    """The planform, span and mean chord of a tabulated planform as tabulated (unscaled)."""
    spec = cfg.wing.planform
    return wing.planform_from_table(
        np.array(spec.radius), np.array(spec.chord), np.array(spec.leading_edge))


def tabulated_scale_ratios(cfg: Any, p: Mapping[str, Scalar], span: Scalar,
                           mean_chord: Scalar) -> tuple[Scalar, list[Scalar], list[Scalar]]:
    """How a scaled table planform changes what was tabulated for the unscaled one: the
    ratios of area, of the uniform-density inertias [yy, xy, xx] (about the flap axis,
    (4.24)-(4.26)) and of the added inertias [yy, xy, xx] ((4.37)-(4.40)), scaled over
    unscaled, each from the planform's own integrals (the root offsets stay as given, so
    these are not pure powers of the scales). All 1 at unit scales."""
    planform, span_0, chord_0 = table_span_and_chord(cfg)
    x_r, y_r = p["wing.root_offset_x"], p["wing.root_offset_y"]
    # unit density: only the ratios are used
    scaled = wing.wing_mass_properties(planform, span, mean_chord, x_r, y_r, 1.0)
    tabulated = wing.wing_mass_properties(planform, span_0, chord_0, x_r, y_r, 1.0)
    added = wing.added_inertias(planform, span, mean_chord, x_r, y_r, 1.0)
    added_0 = wing.added_inertias(planform, span_0, chord_0, x_r, y_r, 1.0)
    return (scaled[0] / tabulated[0], [a / b for a, b in zip(scaled[1:], tabulated[1:],
                                                             strict=True)],
            [a / b for a, b in zip(added, added_0, strict=True)])


def material_property(p: Mapping[str, Scalar], name: str, prop: str) -> Scalar:
    return p[f"materials.{name}.{prop}"]


def flexure_quantities(
    p: Mapping[str, Scalar], prefix: str, material: str, gamma: Scalar, k_theta: Scalar
) -> dict[str, Scalar]:
    E = material_property(p, material, "youngs_modulus")
    L, t, w = (p[f"{prefix}.{k}"] for k in ("length", "thickness", "width"))
    out = {
        "stiffness": flexure.flexure_stiffness(w, t, L, E, gamma, k_theta),
        "buckling_load": flexure.critical_buckling_load(w, t, L, E),
    }
    yield_key = f"materials.{material}.yield_strength"
    if yield_key in p:
        out["max_angle"] = flexure.max_bending_angle(L, t, E, p[yield_key])
    return out


def wing_quantities(
    cfg: Any, p: Mapping[str, Scalar], gamma: Scalar, k_theta: Scalar
) -> dict[str, Scalar]:
    spec = cfg.wing
    out: dict[str, Scalar] = {}
    planform = planform_of(cfg)
    x_r, y_r = p["wing.root_offset_x"], p["wing.root_offset_y"]
    if planform is not None:
        span, mean_chord = span_and_chord(cfg, p)
        out["wing.span"] = span
        out["wing.mean_chord"] = mean_chord
        out["wing.area"] = span * mean_chord
        out["wing.flap_second_moment"] = wing.flap_second_moment(planform, x_r, span)
        out["wing.center_of_pressure_x"] = wing.spanwise_center_of_pressure(planform, span, x_r)
        out["wing.rotational_damping_arm"] = wing.rotational_damping_arm(planform, mean_chord, y_r)
        out["wing.chordwise_cp_offset"], out["wing.chordwise_cp_spread"] = (
            wing.chordwise_pressure_moments(planform, span, mean_chord, x_r, y_r))

    mp = spec.mass_properties
    area_ratio, inertia_ratios, added_ratios = 1.0, [1.0] * 3, [1.0] * 3
    if spec.planform is not None and spec.planform.kind == "table":
        area_ratio, inertia_ratios, added_ratios = tabulated_scale_ratios(
            cfg, p, out["wing.span"], out["wing.mean_chord"])
    if isinstance(mp, GivenWingMass):
        out["wing.mass"] = p["wing.mass_properties.mass"] * area_ratio
        out["wing.inertia_yy"] = p["wing.mass_properties.inertia_yy"] * inertia_ratios[0]
        # a tabulated zero stays zero (its ratio may be 0/0 for a symmetric planform)
        out["wing.inertia_xy"] = (p["wing.mass_properties.inertia_xy"] * inertia_ratios[1]
                                  if mp.inertia_xy != 0 else 0.0)
        if mp.inertia_xx is not None:
            out["wing.inertia_xx"] = p["wing.mass_properties.inertia_xx"] * inertia_ratios[2]
    else:
        sigma = (p["wing.mass_properties.thickness"]
                 * material_property(p, mp.material, "density")) if isinstance(
            mp, UniformWingMass) else wing.areal_density(
            p["wing.mass_properties.membrane_thickness"],
            material_property(p, mp.membrane_material, "density"),
            p["wing.mass_properties.vein_thickness"],
            material_property(p, mp.vein_material, "density"),
            p["wing.mass_properties.vein_area_fraction"],
        )
        m, j_yy, j_xy, j_xx = wing.wing_mass_properties(
            planform, out["wing.span"], out["wing.mean_chord"], x_r, y_r, sigma
        )
        out.update({"wing.mass": m, "wing.inertia_yy": j_yy, "wing.inertia_xy": j_xy,
                    "wing.inertia_xx": j_xx})

    if isinstance(spec.added_inertia, GivenAddedInertia):
        out["wing.added_inertia_yy"] = p["wing.added_inertia.inertia_yy"] * added_ratios[0]
        out["wing.added_inertia_xy"] = (p["wing.added_inertia.inertia_xy"] * added_ratios[1]
                                        if spec.added_inertia.inertia_xy != 0 else 0.0)
        if spec.added_inertia.inertia_xx is not None:
            out["wing.added_inertia_xx"] = (p["wing.added_inertia.inertia_xx"]
                                            * added_ratios[2])
    else:
        j_yy, j_xy, j_xx = wing.added_inertias(
            planform, out["wing.span"], out["wing.mean_chord"], x_r, y_r,
            p["environment.air_density"],
        )
        out.update({"wing.added_inertia_yy": j_yy, "wing.added_inertia_xy": j_xy,
                    "wing.added_inertia_xx": j_xx})

    if spec.pitch_hinge is not None:
        hinge = flexure_quantities(p, "wing.pitch_hinge", spec.pitch_hinge.material, gamma,
                                    k_theta)
        out["wing.pitch_hinge.stiffness"] = hinge["stiffness"]
        if "max_angle" in hinge:
            out["wing.pitch_hinge.max_angle"] = hinge["max_angle"]
    return out
