"""A limit is declared once, as a field of `Limits` (SI, what serves it, how a study states
it: `flapopt.optimize.limit_declarations`): the study's `limits:` settings (their unit,
bounds, default and description, the settings reference's rows) are generated from it,
and a stated limit reaches the NLP under the same name without a line of glue per limit;
every limit the NLP takes is served by a constraint of some device kind or by the NLP
itself."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import casadi as ca
import numpy as np
import pytest
from flapopt.problems.design_settings import (
    PASSED_LIMITS,
    LimitSettings,
    limit_settings_model,
    limits_from,
    stated_values,
)
from flapopt.problems.settings import DriveSetting
from pydantic import ValidationError

import flapopt as fo
from flapopt.devices.registry import kinds
from flapopt.optimize.constraints import (
    ConstraintError,
    Limits,
    OrbitView,
    Rows,
    missing_providers,
    provided_rows,
    requested_limits,
)
from flapopt.optimize.limit_declarations import Stated, declarations, fields_served_by, limit
from flapopt.schema import PositiveAngle
from flapopt.settings_reference import model_sections

from .test_api import DEVICES

#: the `limits:` of a study as they have always been written (YAML keys, in order)
STUDY_FIELDS = ["yield_safety_factor", "buckling", "max_flap_pp", "max_pitch", "toggle_margin",
                "max_actuator_strain", "piezo_field_safety_factor", "wing_safety_factor",
                "max_wing_tip_deflection", "min_assembly_margin", "min_mean_lift",
                "min_lift_to_weight"]


def test_every_stated_limit_is_an_nlp_limit_of_the_same_name():
    names = {f.name for f in fields(Limits)}
    assert set(PASSED_LIMITS) <= names
    assert list(LimitSettings.model_fields) == STUDY_FIELDS
    assert [name for name in STUDY_FIELDS if name != "buckling"] == list(PASSED_LIMITS)


def test_every_nlp_limit_is_served():
    assert set(declarations(Limits)) == {f.name for f in fields(Limits)}
    provided = {c.limit for kind in kinds().values() for c in kind.constraints} - {""}
    assert provided == set(fields_served_by(Limits, "provider"))
    assert set(fields_served_by(Limits, "nlp")) == {"rated_voltage", "min_mean_lift",
                                             "min_lift_to_weight", "power_scale"}
    # a setting of rows is never a limit asked for, whatever its value
    settings = Limits(buckling_end_condition="fixed-fixed", buckling_hinges=("O",),
                      rated_voltage_per="actuator.piezo_thickness", min_assembly_margin=1e-5)
    assert requested_limits(settings) == []


def test_stated_limits_reach_the_nlp_in_si():
    stated = LimitSettings(yield_safety_factor=1.5, max_flap_pp="120 deg", max_pitch="60 deg",
                           toggle_margin="5 deg", max_actuator_strain=5e-4,
                           piezo_field_safety_factor=1.25, wing_safety_factor=2.0,
                           max_wing_tip_deflection=0.1, min_assembly_margin="0.05 mm",
                           min_mean_lift="900 uN", min_lift_to_weight=1.1)
    assert set(stated.model_fields_set) == set(PASSED_LIMITS)
    device = fo.load_device(DEVICES / "lf1203.yaml")
    limits = limits_from(stated, DriveSetting(dc="75 V", ac="75 V"), device, [])
    expected = {"yield_safety_factor": 1.5, "max_flap_pp": math.radians(120),
                "max_pitch": math.radians(60), "toggle_margin": math.radians(5),
                "max_actuator_strain": 5e-4, "piezo_field_safety_factor": 1.25,
                "wing_safety_factor": 2.0, "max_wing_tip_deflection": 0.1,
                "min_assembly_margin": 5e-5, "min_mean_lift": 9e-4, "min_lift_to_weight": 1.1}
    for name, value in expected.items():
        assert getattr(limits, name) == pytest.approx(value, rel=1e-12), name
    # buckling is on by default for a device with coupler hinges, with its settings
    assert (limits.buckling_safety_factor, limits.buckling_hinges) == (1.0, ("A", "B"))


# --- adding a limit: one declaration (and the provider's rows) ---------------------------

@dataclass(frozen=True)
class LimitsWithFlapAngle(Limits):
    """`Limits` with one limit more, declared as every limit of `Limits` is."""

    max_flap_angle: float | None = limit(Stated(
        PositiveAngle, "The flap angle within this bound at every mesh point."))


@dataclass(frozen=True)
class FlapAngle:
    """Its provider, as a device kind would list it: phi / phi_max <= 1 at every point."""

    limit: str = "max_flap_angle"

    def groups(self, view: OrbitView, limits: LimitsWithFlapAngle) -> list[Rows]:
        phi = view.q[view.flap_index, :].T
        return [Rows("flap_angle", "point", phi / limits.max_flap_angle, -np.inf, 1.0)]


def test_a_limit_declared_once_is_a_study_setting_with_its_unit_and_documentation():
    settings = limit_settings_model(LimitsWithFlapAngle)
    assert list(settings.model_fields) == [*STUDY_FIELDS, "max_flap_angle"]
    stated = settings(max_flap_angle="30 deg")
    assert stated_values(stated)["max_flap_angle"] == pytest.approx(math.radians(30))
    assert stated_values(settings())["max_flap_angle"] is None     # not imposed
    with pytest.raises(ValidationError, match=r"max_flap_angle\n.*expected an angle"):
        settings(max_flap_angle="30 mm")
    with pytest.raises(ValidationError, match=r"max_flap_angle\n.*expected a positive angle"):
        settings(max_flap_angle="-30 deg")
    schema = settings.model_json_schema()["properties"]["max_flap_angle"]
    assert schema["description"] == "The flap angle within this bound at every mesh point."
    rows = model_sections(settings, "settings.limits", 4)
    assert ("| `max_flap_angle` | quantity \\| null | rad (e.g. `60 deg`) | none | The flap "
            "angle within this bound at every mesh point. |") in rows


def test_a_limit_declared_once_reaches_the_nlp_through_its_provider():
    stated = limit_settings_model(LimitsWithFlapAngle)(max_flap_angle="30 deg")
    limits = LimitsWithFlapAngle(**{name: stated_values(stated)[name]
                                    for name in (*PASSED_LIMITS, "max_flap_angle")})
    assert limits.max_flap_angle == pytest.approx(math.radians(30))
    assert "max_flap_angle" in requested_limits(limits)
    assert missing_providers(limits, []) == ["yield_safety_factor", "max_flap_angle"]
    assert missing_providers(limits, [FlapAngle()]) == ["yield_safety_factor"]
    q = ca.SX.sym("q", 2, 3)
    view = OrbitView(("phi", "psi"), q, {}, lambda name: None, 0, ca.SX.sym("phi_hi"),
                     ca.SX.sym("phi_lo"), lambda name: None)
    unasked = LimitsWithFlapAngle(yield_safety_factor=None)
    assert provided_rows(view, unasked, [FlapAngle()]) == []
    asked = LimitsWithFlapAngle(yield_safety_factor=None, max_flap_angle=0.5)
    (rows,) = provided_rows(view, asked, [FlapAngle()])
    assert (rows.name, rows.scope, rows.upper) == ("flap_angle", "point", 1.0)
    value = ca.Function("rows", [q], [rows.expression])(np.array([[0.1, 0.2, 0.4], [0, 0, 0]]))
    assert np.allclose(np.asarray(value).ravel(), [0.2, 0.4, 0.8])
    with pytest.raises(ConstraintError, match="max_flap_angle"):
        provided_rows(view, asked, [])
