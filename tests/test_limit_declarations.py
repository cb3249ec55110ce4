"""A limit is stated once in a study (`LimitSettings`, with its unit) and reaches the NLP
under the same name (`Limits`, SI) without a line of glue per limit; every limit the
NLP takes is served by a constraint of some device kind or by the NLP itself."""

from __future__ import annotations

import math
from dataclasses import fields

import pytest
from flapopt.problems.design_settings import PASSED_LIMITS, LimitSettings, limits_from
from flapopt.problems.settings import DriveSetting

import flapopt as fo
from flapopt.devices.registry import kinds
from flapopt.optimize.constraints import GENERIC_LIMITS, LIMIT_SETTINGS, Limits

from .test_api import DEVICES


def test_every_stated_limit_is_an_nlp_limit_of_the_same_name():
    names = {f.name for f in fields(Limits)}
    assert set(PASSED_LIMITS) <= names
    assert set(LimitSettings.model_fields) - set(PASSED_LIMITS) == {"buckling"}


def test_every_nlp_limit_is_served():
    provided = {c.limit for kind in kinds().values() for c in kind.constraints} - {""}
    limits = {f.name for f in fields(Limits)} - set(LIMIT_SETTINGS)
    assert provided <= limits, provided - limits
    assert limits - provided == set(GENERIC_LIMITS)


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
