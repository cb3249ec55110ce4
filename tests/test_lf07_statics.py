"""LF07 static response against Sec. 3.4.2 (0.244 deg/um, 7.3 deg/kV, 31.24 um/kV).

With the reference positions of Table 3.4.2 taken literally (links flat, x from the toggle
r1_0, x_ref = 98 um) the model settles 3.2 deg from the flat state and gives 19.0 deg/kV,
44.4 um/kV and 0.43 deg/um: the dissertation's numbers are not reproduced (see the note on
issue 2). The tight comparisons are kept as strict expected failures so that a fix shows.
"""

import math

import numpy as np
import pytest
from flapopt.problems.static import low_voltage_gains

from flapopt.analysis.statics import StaticSolver, rest_guess
from flapopt.models import build_model


@pytest.fixture(scope="module")
def gains(lf07):
    model = build_model(lf07, "vacuum")
    solver = StaticSolver(model)
    p = model.parameter_vector(lf07.parameters)
    rest = solver.solve(0.0, p, rest_guess(model, lf07.parameters))
    assert rest.converged
    dq = low_voltage_gains(solver, p, rest.q)
    return math.degrees(dq[0]) * 1e3, dq[1] * 1e9, rest.q


def test_lf07_rest_state_is_near_the_flat_state(gains):
    _, _, q = gains
    assert abs(math.degrees(q[0])) < 5.0
    assert 0 < q[1] < 98e-6


def test_lf07_actuator_gain_order_of_magnitude(gains):
    _, x_gain, _ = gains
    assert 31.24 / 2 < x_gain < 31.24 * 2


@pytest.mark.xfail(strict=True, reason="known gap: model 44 um/kV vs measured 31.24 um/kV")
def test_lf07_actuator_gain_31_um_per_kV(gains):
    assert gains[1] == pytest.approx(31.24, rel=0.1)


@pytest.mark.xfail(strict=True, reason="known gap: model 19 deg/kV vs measured 7.3 deg/kV")
def test_lf07_flap_gain_7_3_deg_per_kV(gains):
    assert gains[0] == pytest.approx(7.3, rel=0.1)


def test_lf1203_static_response_is_smooth_and_monotonic(lf1203):
    model = build_model(lf1203, "vacuum")
    solver = StaticSolver(model)
    p = model.parameter_vector(lf1203.parameters)
    voltages = np.arange(-150.0, 151.0, 25.0)
    points = solver.sweep(voltages, p, rest_guess(model, lf1203.parameters))
    assert all(pt.converged for pt in points)
    phi = np.array([pt.q[0] for pt in points])
    assert np.all(np.diff(phi) > 0)
    assert points[6].q[0] == pytest.approx(math.radians(2.5), abs=1e-12)  # 0 V
