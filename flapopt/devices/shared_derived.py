"""Derived quantities of the parts that device families share (floats or CasADi
symbols): a flexure hinge's stiffness (4.7), allowed angle (3.1) and buckling load
(3.2); the wing's planform integrals, masses, inertias and added inertias (4.24-4.40) and
its pitch hinge."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from flapopt.components import flexure, wing, wing_structure
from flapopt.devices.shared_schema import (
    GivenAddedInertia,
    GivenWingMass,
    LayeredWingMass,
    UniformWingMass,
)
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


def _structure(p: Mapping[str, Scalar], planform: Any, span: Scalar, mean_chord: Scalar,
               x_r: Scalar, y_r: Scalar, sigma: Scalar, line_mass: Scalar, width: Scalar,
               thickness: Scalar, material: str) -> dict[str, Scalar]:
    """The wing's cantilever (`components.wing_structure`), a rectangle of `width` and
    `thickness` of `material`: the load shapes of a sheet of areal density sigma with a
    line mass along its leading edge, the bending stiffness, the stress per root moment
    and the strength."""
    shapes = wing_structure.load_shapes(planform, span, mean_chord, x_r, y_r, sigma,
                                        line_mass)
    out = {f"wing.structure.{name}": getattr(shapes, name) for name in (
        "aero_moment_arm", "aero_deflection", "flap_moment", "flap_deflection",
        "pitch_moment", "pitch_deflection")}
    out["wing.structure.bending_stiffness"] = wing_structure.rectangle_bending_stiffness(
        width, thickness, material_property(p, material, "youngs_modulus"))
    out["wing.structure.stress_per_moment"] = wing_structure.rectangle_root_stress(
        1.0, width, thickness)
    strength = f"materials.{material}.yield_strength"
    if strength in p:
        out["wing.structure.strength"] = p[strength]
    return out


def _leading_edge_spar(spec: Any, p: Mapping[str, Scalar], planform: Any, span: Scalar,
                       mean_chord: Scalar, x_r: Scalar, y_r: Scalar,
                       out: dict[str, Scalar]) -> None:
    """A spar along the leading edge: its mass and inertias added to the wing's, and the
    structure it makes with the wing's sheet (of the wing's mean areal density: a
    measured wing mass is taken as spread evenly over its planform)."""
    spar = spec.leading_edge_spar
    prefix = "wing.leading_edge_spar"
    mu = (p[f"{prefix}.width"] * p[f"{prefix}.thickness"]
          * material_property(p, spar.material, "density"))
    sigma = out["wing.mass"] / out["wing.area"]
    mass, j_yy, j_xy, j_xx = wing_structure.leading_edge_spar_mass_properties(
        planform, span, mean_chord, x_r, y_r, mu)
    out.update(_structure(p, planform, span, mean_chord, x_r, y_r, sigma, mu,
                          p[f"{prefix}.width"], p[f"{prefix}.thickness"], spar.material))
    out[f"{prefix}.mass"] = mass
    out["wing.mass"] = out["wing.mass"] + mass
    out["wing.inertia_yy"] = out["wing.inertia_yy"] + j_yy
    out["wing.inertia_xy"] = out["wing.inertia_xy"] + j_xy
    if "wing.inertia_xx" in out:
        out["wing.inertia_xx"] = out["wing.inertia_xx"] + j_xx


#: SI and display units of the wing structure's derived quantities
STRUCTURE_UNITS: dict[str, tuple[str, str]] = {
    "wing.leading_edge_spar.mass": ("kg", "mg"),
    "wing.structure.aero_moment_arm": ("m", "mm"),
    "wing.structure.aero_deflection": ("m^3", "mm^3"),
    "wing.structure.flap_moment": ("kg*m^2", "mg*mm^2"),
    "wing.structure.flap_deflection": ("kg*m^4", "kg*m^4"),
    "wing.structure.pitch_moment": ("kg*m^2", "mg*mm^2"),
    "wing.structure.pitch_deflection": ("kg*m^4", "kg*m^4"),
    "wing.structure.bending_stiffness": ("N*m^2", "N*m^2"),
    "wing.structure.stress_per_moment": ("1/m^3", "1/m^3"),
    "wing.structure.strength": ("Pa", "MPa"),
}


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
        assert planform is not None   # the schema asks for one for a layered or uniform mass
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
        if isinstance(mp, LayeredWingMass) and mp.structural_veins:
            # the veins run spanwise: their total width is the vein area fraction of c_bar
            out.update(_structure(
                p, planform, out["wing.span"], out["wing.mean_chord"], x_r, y_r, sigma, 0.0,
                p["wing.mass_properties.vein_area_fraction"] * out["wing.mean_chord"],
                p["wing.mass_properties.vein_thickness"], mp.vein_material))
    if spec.leading_edge_spar is not None:
        _leading_edge_spar(spec, p, planform, out["wing.span"], out["wing.mean_chord"], x_r,
                           y_r, out)

    if isinstance(spec.added_inertia, GivenAddedInertia):
        out["wing.added_inertia_yy"] = p["wing.added_inertia.inertia_yy"] * added_ratios[0]
        out["wing.added_inertia_xy"] = (p["wing.added_inertia.inertia_xy"] * added_ratios[1]
                                        if spec.added_inertia.inertia_xy != 0 else 0.0)
        if spec.added_inertia.inertia_xx is not None:
            out["wing.added_inertia_xx"] = (p["wing.added_inertia.inertia_xx"]
                                            * added_ratios[2])
    else:
        assert planform is not None   # the schema asks for one for computed added inertias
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
        if not isinstance(mp, GivenWingMass):
            # a measured wing mass includes its hinge; one built from layers does not
            out["wing.pitch_hinge.mass"] = flexure.flexure_mass(
                p["wing.pitch_hinge.width"], p["wing.pitch_hinge.thickness"],
                p["wing.pitch_hinge.length"],
                material_property(p, spec.pitch_hinge.material, "density"))
    return out
