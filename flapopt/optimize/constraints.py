"""Design constraints as providers: each device kind lists the constraints its models can
express (`DeviceKind.constraints`), and the design NLP assembles the ones a study's
limits ask for. A limit that no provider of the device serves is an error
(`missing_providers`), and a provider that cannot find a quantity it needs raises — a
constraint is never dropped silently.

A provider sees the orbit through an `OrbitView` and returns `Rows`: named groups of
rows, each dimensionless and O(1), that declare their scope:

- `point` rows are one per mesh point, each a function of that point's state, of the
  design s = [drive, p, c(p)] and of the NLP's flap bounds: e.g. a hinge's bending (3.1)
  at every mesh point;
- `design` rows are functions of the design and the flap bounds alone, or of means
  over the orbit (`OrbitView.mean`, the collocation quadrature): e.g. the assembly
  condition (4.1).

The design NLP assembles its derivatives interval by interval (`optimize.kernels`), so
the scope is checked when the NLP is built: a point row that depends on another mesh
point's state, or a design row that depends on any, is refused (ConstraintError naming
the group) rather than misfiled."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from typing import Annotated, Literal, Protocol, TypeAlias

import casadi as ca
import numpy as np
from annotated_types import Gt, Lt

from flapopt.components.flexure import BUCKLING_END_CONDITIONS
from flapopt.optimize.limit_declarations import Stated, fields_served_by, limit, setting
from flapopt.schema import ConfigError, Force, LengthOrZero, PositiveAngle, SafetyFactor

Symbolic: TypeAlias = ca.SX | ca.MX
Scope = Literal["point", "design"]
ASSEMBLY_SCALE = 1e-3   # m: the assembly margin is compared in millimetres


@dataclass(frozen=True)
class Rows:
    """Rows of the constraint group `name` with their bounds (each broadcast over the
    rows). `point`: a column with one entry per mesh point of the view; `design`: a
    column of any length that depends on no point's state. Consecutive Rows of one name
    form one group (e.g. the flap bounds at every point and their range)."""

    name: str
    scope: Scope
    expression: Symbolic
    lower: float | np.ndarray
    upper: float | np.ndarray


#: the limits a study states as numbers without a unit, with their bounds
_STRAIN = Annotated[float, Gt(0), Lt(0.1)]
_FRACTION_OF_SPAN = Annotated[float, Gt(0), Lt(1)]
_POSITIVE_RATIO = Annotated[float, Gt(0)]


@dataclass(frozen=True)
class Limits:
    """Strength, validity and performance limits of a design (SI, radians).

    A limit left None is not imposed. The critical load of buckling is (3.2) for a
    fixed-free flexure times the factor of `buckling_end_condition`.

    Each field is declared once here (`flapopt.optimize.limit_declarations`): `limit` or
    `setting`, what serves it, and how a study states it (`Stated`: a study's `limits:`
    are generated from these, `flapopt.problems.design_settings.LimitSettings`). The
    buckling fields are stated as the study's nested `buckling`, the voltage rating is the
    device's, the power row's scale the Pareto front's (`limits_from`)."""

    yield_safety_factor: float | None = limit(Stated(
        SafetyFactor, "Every hinge's bending within its allowed angle (3.1) with this "
        "safety factor at every mesh point.", default=1.0))
    buckling_safety_factor: float | None = limit()
    buckling_end_condition: str = setting("fixed-free")
    buckling_hinges: tuple[str, ...] = setting(("A", "B"))
    rated_voltage: float | None = limit(served_by="nlp")
    #: a parameter the rating is proportional to (the piezo-layer thickness: a rated
    #: field), with the rated voltage holding at its base value; None: a fixed rating
    rated_voltage_per: str | None = setting(None)
    max_flap_pp: float | None = limit(Stated(
        PositiveAngle, "The flap angle's peak-to-peak over the cycle within this angle."))
    max_pitch: float | None = limit(Stated(
        PositiveAngle, "The wing's pitch angle within plus or minus this angle at every "
        "mesh point (the quasi-steady normal-force coefficient's range of validity)."))
    toggle_margin: float | None = limit(Stated(
        PositiveAngle, "The flap angle at least this far from the slider-rocker's toggle "
        "(dead-point) angle at every mesh point."))
    max_actuator_strain: float | None = limit(Stated(
        _STRAIN, "Bending strain at the actuator's root from the transmission's load (a "
        "number, e.g. 5.0e-4)."))
    piezo_field_safety_factor: float | None = limit(Stated(
        SafetyFactor, "Every piezo layer's field within its material's limits along and "
        "against poling over the whole cycle, with this safety factor (>= 1); the "
        "actuator's voltage rating then stays the amplifier's fixed rating."))
    wing_safety_factor: float | None = limit(Stated(
        SafetyFactor, "The wing's structure (spar or structural veins) within its strength "
        "with this safety factor at every mesh point."))
    max_wing_tip_deflection: float | None = limit(Stated(
        _FRACTION_OF_SPAN, "The wing's tip deflection within this fraction of its span at "
        "every mesh point."))
    #: a setting of the always-on assembly row (`Assembly`)
    min_assembly_margin: float = setting(0.0, Stated(
        LengthOrZero, "The least margin of the assembly condition (4.1) the design keeps; "
        "0 allows the degenerate slider-rocker whose toggle slider position r1_0 (4.3) is "
        "0.", default=0.0))
    min_mean_lift: float | None = limit(Stated(
        Force, "The least mean lift over the cycle the design keeps."), served_by="nlp")
    min_lift_to_weight: float | None = limit(Stated(
        _POSITIVE_RATIO, "The least mean lift over the device's weight the design keeps."),
        served_by="nlp")
    #: scale [W] of the mean-input-power row kept for epsilon-constraint solves (Pareto)
    power_scale: float | None = limit(served_by="nlp")


class ConstraintError(ConfigError):
    """A constraint that cannot be built: no provider serves a requested limit, or one
    needs a model output or derived quantity the model does not have (exit 2)."""


@dataclass(frozen=True)
class OrbitView:
    """What a constraint provider sees of the orbit in the NLP: coordinates q (n x the
    view's mesh points), outputs by name (1 x points), derived quantities by name, the
    flap coordinate's index, the NLP's bounds on it (phi_hi, phi_lo), the means of
    outputs over the period (collocation quadrature) by name, and the model's drive
    outputs by name (scalars of the drive and the design, `Model.drive_outputs`). A view
    covers the whole mesh or one interval's points: point rows are written for any number
    of points."""

    coordinates: tuple[str, ...]
    q: Symbolic
    outputs: dict[str, Symbolic]
    derived_lookup: Callable[[str], Symbolic | None]
    flap_index: int
    phi_hi: Symbolic
    phi_lo: Symbolic
    mean_lookup: Callable[[str], Symbolic | None]
    drive_outputs: dict[str, Symbolic] = field(default_factory=dict)

    @property
    def size(self) -> int:
        return self.q.shape[1]

    def output(self, name: str, needed_by: str) -> Symbolic:
        if name not in self.outputs:
            raise ConstraintError(f"{needed_by}: the model has no output {name!r}")
        return self.outputs[name]

    def derived(self, name: str, needed_by: str) -> Symbolic:
        value = self.derived_lookup(name)
        if value is None:
            raise ConstraintError(f"{needed_by}: the device has no derived quantity {name!r}")
        return value

    def coordinate(self, name: str, needed_by: str) -> Symbolic:
        if name not in self.coordinates:
            raise ConstraintError(f"{needed_by}: the model has no coordinate {name!r}")
        return self.q[self.coordinates.index(name), :].T

    def mean(self, name: str, needed_by: str) -> Symbolic:
        """The mean of an output over the period (for design rows)."""
        value = self.mean_lookup(name) if name in self.outputs else None
        if value is None:
            raise ConstraintError(f"{needed_by}: the model has no output {name!r}")
        return value


class ConstraintProvider(Protocol):
    """Serves one limit (a `Limits` field, or '' for a constraint that always applies)."""

    @property
    def limit(self) -> str: ...

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]: ...


@dataclass(frozen=True)
class HingeBending:
    """Every hinge's bending within its allowed angle (3.1), with the yield safety
    factor: SF_y |theta| / theta_max <= 1 at every mesh point (`<hinge>.bending`)."""

    limit: str = "yield_safety_factor"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        ratios = [name for name in view.outputs if name.endswith(".bending_ratio")]
        if not ratios:
            raise ConstraintError("yield_safety_factor: the model reports no hinge bending")
        return [Rows(name.removesuffix("_ratio"), "point",
                     limits.yield_safety_factor * view.outputs[name].T, -1.0, 1.0)
                for name in ratios]


@dataclass(frozen=True)
class CouplerBuckling:
    """Buckling (3.2) of the named hinges under the compressive actuator force, with the
    end-condition factor: SF_b max(0, -F_act) / (k_end F_crit) <= 1 (`flexures.<H>.buckling`)."""

    limit: str = "buckling_safety_factor"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        end_factor = BUCKLING_END_CONDITIONS[limits.buckling_end_condition]
        force = view.output("actuator_force", "buckling")
        out = []
        for hinge in limits.buckling_hinges:
            critical = view.derived(f"flexures.{hinge}.buckling_load", f"buckling of {hinge}")
            compression = -force.T * limits.buckling_safety_factor
            out.append(Rows(f"flexures.{hinge}.buckling", "point",
                            compression / (critical * end_factor), -np.inf, 1.0))
        return out


@dataclass(frozen=True)
class ActuatorStrain:
    """The bending strain at the actuator's clamped root from the tip force it exerts
    on the transmission within a bound: |F_act| L (t_p + t_m/2) / EI <= epsilon_max at
    every mesh point (`actuator.strain`; `bimorph.root_strain_per_tip_force`). A ceramic
    cracks in tension; this bounds the resonant amplification of the actuator's stroke."""

    limit: str = "max_actuator_strain"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        force = view.output("actuator_force", "max_actuator_strain")
        per_force = view.derived("actuator.root_strain_per_force", "max_actuator_strain")
        return [Rows("actuator.strain", "point",
                     force.T * per_force / limits.max_actuator_strain, -1.0, 1.0)]


@dataclass(frozen=True)
class PiezoFieldLimits:
    """Every piezo layer's field within its material's limits over the whole cycle, with
    a safety factor: SF E / E_max <= 1 along poling and SF (-E) / E_against <= 1 against
    it, E at both extremes V_DC +- V_AC of the drive (the fields are linear in V, so the
    two extremes bound the cycle exactly; `actuator.field_along`, `actuator.field_against`).
    It replaces a stack voltage rating for the actuator: a layer driven against its
    poling beyond a fraction of the coercive field depolarises (Appendix A.1)."""

    limit: str = "piezo_field_safety_factor"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        names = [n for n in view.drive_outputs if n.startswith("actuator.layer_")
                 and ".field_" in n]
        if not names:
            raise ConstraintError("piezo_field_safety_factor: the model reports no piezo "
                                  "layer fields (a piezo material without field limits?)")
        layer_fields = ca.vertcat(*(view.drive_outputs[n] for n in names))
        along = view.derived("actuator.max_field_along_poling", "piezo_field_safety_factor")
        against = view.derived("actuator.max_field_against_poling",
                               "piezo_field_safety_factor")
        factor = limits.piezo_field_safety_factor
        assert factor is not None   # served only when requested
        return [Rows("actuator.field_along", "design", factor * layer_fields / along,
                     -np.inf, 1.0),
                Rows("actuator.field_against", "design", -factor * layer_fields / against,
                     -np.inf, 1.0)]


@dataclass(frozen=True)
class WingStrength:
    """The wing's structure (leading-edge spar or structural veins) within its strength at
    every mesh point, with a safety factor: SF |sigma_root| / sigma_y <= 1
    (`wing.structure.stress`)."""

    limit: str = "wing_safety_factor"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        ratio = view.output("wing.structure.stress_ratio", "wing_safety_factor (a wing with "
                            "a leading_edge_spar or structural_veins of a material with a "
                            "yield strength)")
        return [Rows("wing.structure.stress", "point", limits.wing_safety_factor * ratio.T,
                     -1.0, 1.0)]


@dataclass(frozen=True)
class WingDeflection:
    """The wing's tip deflection within a fraction of its span at every mesh point, which
    keeps the rigid wing of the quasi-steady aerodynamics meaningful
    (`wing.structure.deflection`)."""

    limit: str = "max_wing_tip_deflection"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        ratio = view.output("wing.structure.deflection_ratio", "max_wing_tip_deflection (a "
                            "wing with a leading_edge_spar or structural_veins)")
        return [Rows("wing.structure.deflection", "point",
                     ratio.T / limits.max_wing_tip_deflection, -1.0, 1.0)]


@dataclass(frozen=True)
class FrameLoad:
    """A frame sized by its rated load reacts at most that load: |F_act| / F_rated <= 1
    at every mesh point (`frame_load`), where the device sizes its frame that way
    (`transmission.frame_rated_load`); nothing otherwise."""

    limit: str = ""

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        if "transmission.frame.load_ratio" not in view.outputs:
            return []
        return [Rows("frame_load", "point", view.outputs["transmission.frame.load_ratio"].T,
                     -1.0, 1.0)]


@dataclass(frozen=True)
class Assembly:
    """The slider-rocker assembles: condition (4.1), margin >= `min_assembly_margin`
    (`assembly`). At margin 0 the toggle slider position r1_0 = sqrt((r3 - r2)^2 - r4^2)
    of (4.3) is 0 and its derivative infinite, so a design pressing on (4.1) needs a
    positive least margin."""

    limit: str = ""

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        margin = view.derived("transmission.assembly_margin", "assembly")
        return [Rows("assembly", "design",
                     (margin - limits.min_assembly_margin) / ASSEMBLY_SCALE, 0.0, np.inf)]


@dataclass(frozen=True)
class FlapStroke:
    """Peak-to-peak flap within a bound, through the NLP's bounds phi_lo <= phi <= phi_hi
    (an exact peak-to-peak at the mesh points, `flap_pp`)."""

    limit: str = "max_flap_pp"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        phi = view.q[view.flap_index, :].T
        return [Rows("flap_pp", "point", phi - view.phi_hi, -np.inf, 0.0),
                Rows("flap_pp", "point", view.phi_lo - phi, -np.inf, 0.0),
                Rows("flap_pp", "design", (view.phi_hi - view.phi_lo) / limits.max_flap_pp,
                     -np.inf, 1.0)]


@dataclass(frozen=True)
class PitchAmplitude:
    """|psi| within a bound (validity of the quasi-steady C_N(alpha), `pitch`)."""

    limit: str = "max_pitch"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        psi = view.coordinate("psi", "max_pitch")
        return [Rows("pitch", "point", psi / limits.max_pitch, -1.0, 1.0)]


@dataclass(frozen=True)
class DeadPointMargin:
    """phi >= the slider-rocker's toggle angle + a margin at every mesh point, which keeps
    the linearised kinematics of (4.16) meaningful (`toggle`)."""

    limit: str = "toggle_margin"

    def groups(self, view: OrbitView, limits: Limits) -> list[Rows]:
        toggle = view.derived("transmission.toggle_flap_angle", "toggle_margin")
        phi = view.q[view.flap_index, :].T
        return [Rows("toggle", "point", (phi - toggle) / limits.toggle_margin, 1.0, np.inf)]


def requested_limits(limits: Limits) -> list[str]:
    """The limits a Limits object asks for (set, not None; not a setting)."""
    settings = fields_served_by(type(limits), "setting")
    return [f.name for f in fields(limits) if f.name not in settings
            and getattr(limits, f.name) is not None]


def missing_providers(limits: Limits, providers: Sequence[ConstraintProvider]) -> list[str]:
    """The requested limits that neither the NLP nor any provider serves."""
    served = set(fields_served_by(type(limits), "nlp")) | {p.limit for p in providers}
    return [name for name in requested_limits(limits) if name not in served]


def provided_rows(view: OrbitView, limits: Limits,
                  providers: Sequence[ConstraintProvider]) -> list[Rows]:
    """The rows of every provider whose limit is requested (or that always applies)."""
    missing = missing_providers(limits, providers)
    if missing:
        raise ConstraintError(f"no constraint of this device serves {', '.join(missing)}")
    asked = set(requested_limits(limits))
    return [rows for provider in providers if not provider.limit or provider.limit in asked
            for rows in provider.groups(view, limits)]
