"""Masses that follow the design: the actuator's non-layer mass per area, a frame sized by
the peak load it reacts, the pitch hinge of a wing built from layers — against closed
forms, and a frame rating the optimiser sets to the peak load of its own orbit."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from flapopt.analysis.periodic import Drive
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.schema import ConfigError

from .conftest import DEVICES
from .derivatives import assert_outputs_differentiate_exactly
from .design_solves import solve_design


def _device(tmp_path, source: str = "lf1203.yaml", **sections) -> Device:
    data = yaml.safe_load((DEVICES / source).read_text())
    for section, values in sections.items():
        data[section] = {k: v for k, v in {**data[section], **values}.items()
                         if v is not None}
    path = tmp_path / "d.yaml"
    path.write_text(yaml.safe_dump(data))
    return Device.from_config(load_device(path))


LAYERED_ACTUATOR = {"mass": None, "clamped_length": "2.16 mm", "extra_mass": "1.0 mg",
                    "extra_mass_per_area": "0.3 mg/mm^2"}
FILM_TRANSMISSION = {"mass": None, "link_thickness": "250 um",
                     "frame_mass_per_load": "0.17 mg/mN", "frame_rated_load": "100 mN"}


def test_actuator_mass_from_its_layers_its_area_and_a_clamp(tmp_path):
    """w L (2 rho_p t_p + rho_s t_s) + m_clamp + sigma_extra w L, L = 13.84 + 2.16 mm."""
    d = _device(tmp_path, actuator=LAYERED_ACTUATOR).derived()
    w, length = 2e-3, 16e-3
    layers = w * length * (2 * 7500 * 135e-6 + 1600 * 115e-6)
    expected = layers + 1.0e-6 + 0.3e-6 / 1e-6 * w * length
    assert d["mass.actuator"] == pytest.approx(expected, rel=1e-12)


def test_frame_mass_follows_its_rated_load(tmp_path):
    base = _device(tmp_path, transmission={**FILM_TRANSMISSION, "frame_mass_per_load": None,
                                           "frame_rated_load": None}).derived()
    sized = _device(tmp_path, transmission=FILM_TRANSMISSION).derived()
    assert sized["mass.mechanism"] - base["mass.mechanism"] == pytest.approx(
        0.17e-6 / 1e-3 * 0.1, rel=1e-12)                    # 17 mg for 100 mN


def test_a_frame_sized_by_load_needs_both_numbers(tmp_path):
    with pytest.raises(ConfigError, match="frame_mass_per_load and frame_rated_load"):
        _device(tmp_path, transmission={**FILM_TRANSMISSION, "frame_rated_load": None})


def test_pitch_hinge_mass_counts_for_a_wing_built_from_layers_only(tmp_path):
    """A measured wing mass (LF1203, Table 4.3.4) includes its hinge: its budget is
    unchanged (122.37 mg, Table 4.3.3); the redesign's wing is built from layers, so its
    7.5 um x 4.857 mm x 352 um SUEX hinge adds rho w t L."""
    lf1203 = Device.from_config(load_device(DEVICES / "lf1203.yaml")).derived()
    assert lf1203["mass.pitch_hinge"] == 0.0
    assert lf1203["mass.total"] == pytest.approx(122.37e-6, rel=1e-3)
    redesign = Device.from_config(load_device(DEVICES / "lf1203_redesign.yaml")).derived()
    assert redesign["mass.pitch_hinge"] == pytest.approx(1190 * 4.857e-3 * 7.5e-6 * 352e-6,
                                                         rel=1e-12)


def test_the_optimum_rates_the_frame_for_the_peak_load_of_its_orbit(tmp_path):
    """With the rated load a design variable its mass makes the optimiser rate the frame
    for exactly the largest |F_act| at the mesh points of its orbit: `frame_load` binds and
    the rating equals that peak; the verification keeps every limit."""
    device = _device(tmp_path, transmission=FILM_TRANSMISSION)
    variables = [DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0),
                 DesignVariable("transmission.frame_rated_load", 1e-3, 1.0, 0.1, 0.1,
                                log=True)]
    optimizer, solution, active = solve_design(
        device, variables, Limits(yield_safety_factor=1.0, max_pitch=math.radians(60)),
        Drive(37.0, 75.0, 75.0), (25.0, 50.0, 26))
    assert solution.success, solution.status
    assert "frame_load" in active
    model = optimizer.model
    orbit = optimizer.orbit_of(solution)
    mesh_states = orbit.states
    n = model.n
    voltage = orbit.drive.dc + orbit.drive.ac * np.sin(2 * np.pi * orbit.mesh.times)
    y = np.asarray(model.outputs(mesh_states[:n], mesh_states[n:], voltage[None, :],
                                 orbit.p))
    force = y[model.output_names.index("actuator_force")]
    assert solution.values["transmission.frame_rated_load"] == pytest.approx(
        np.max(np.abs(force)), rel=1e-6)
    checks, _ = optimizer.verify(solution)
    assert checks["verified"] and checks["constraint_violations"] == []


def test_every_design_limit_is_reported_with_a_value(tmp_path):
    """An orbit of a device with a load-sized frame reports the peak of each limit ratio,
    the actuator's root strain and |psi|, and the layer fields — the quantities the
    optimiser limits — and a sweep or tolerance point (`orbit_point`) gives each of its
    outputs a value, so a yield can be counted against the same limits."""
    from flapopt.problems.orbit_point import OrbitPoint, orbit_outputs

    from flapopt.analysis.orbit_report import orbit_samples, report
    from flapopt.analysis.periodic import PeriodicOrbitSolver
    from flapopt.models import build_model

    device = _device(tmp_path, transmission=FILM_TRANSMISSION)
    model = build_model(device, "air", "linearised")
    p = model.parameter_vector(device.parameters)
    orbit = PeriodicOrbitSolver(model).solve_from_rest(
        Drive(37.0, 75.0, 75.0), p, model.reference_coordinates(p).full().ravel())
    assert orbit.converged, orbit.status
    point = report(model, orbit.drive, orbit.p, *orbit_samples(orbit))
    force = point["peak_ratio"]["transmission.frame.load_ratio"] * 0.1      # rated 100 mN
    assert point["peak_actuator_root_strain"] == pytest.approx(
        force * device.derived()["actuator.root_strain_per_force"], rel=1e-9)
    assert 0 < point["peak_abs_psi_deg"] < 90
    point["floquet_max_abs"] = point["closure_error"] = 0.0      # from the orbit's checks
    for name, quantity in orbit_outputs(model).items():
        assert OrbitPoint._reported(point, quantity, device) is not None, name


def test_frame_load_and_root_strain_rows_have_exact_derivatives(tmp_path):
    """AD derivative of the frame's load ratio and the actuator's root strain in
    (q, q', V, p) against central differences."""
    from flapopt.models import build_model

    device = _device(tmp_path, transmission=FILM_TRANSMISSION)
    model = build_model(device, "air")
    x0 = np.concatenate([[0.1, 0.2, 150.0, -80.0, 120.0],
                         model.parameter_vector(device.parameters)])
    assert_outputs_differentiate_exactly(
        model, ["transmission.frame.load_ratio", "actuator.root_strain"], x0)
