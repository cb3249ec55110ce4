"""The output catalogue (`flapopt.outputs`): one declaration of a quantity gives its column
key, its value in an orbit's report and a sweep point's outputs, and its exact
sensitivity; a model declares the units of its outputs."""

from __future__ import annotations

import casadi as ca
import pytest

from flapopt import outputs
from flapopt.models.common import SymbolicParameters
from flapopt.models.lagrangian import lagrangian_model
from flapopt.outputs import MICROMETRE, MICRONEWTON, Output, column, key

from .test_sweep import ORBIT, check_against_differences, point_setup, write_study

#: a quantity no committed study reports: the mean of the transmission's position x
MEAN_X = Output("mean_transmission_position", "the mean position x of the actuator's tip",
                "mean:x", MICROMETRE, requires=("x",))


@pytest.fixture
def extended_catalogue(monkeypatch):
    """The catalogue with one more declaration, MEAN_X."""
    monkeypatch.setattr(outputs, "CATALOGUE", [*outputs.CATALOGUE, MEAN_X])


def test_keys_keep_todays_convention():
    assert key("mean_lift") == outputs.MEAN_LIFT == "mean_lift_uN"
    assert key("frequency") == "frequency_hz"
    assert key("lift_to_weight") == "lift_to_weight"
    assert column("actuator.layer_a.field_high", outputs.FIELD) == (
        "actuator.layer_a.field_high_V_per_um")
    assert column("mean_transmission_position", MICROMETRE) == "mean_transmission_position_um"


def test_one_declaration_is_an_orbit_points_output_with_its_sensitivity(
        tmp_path, extended_catalogue):
    from flapopt.analysis.orbit_report import orbit_samples, report
    from flapopt.analysis.periodic import Drive

    path = write_study(tmp_path, "mean_x", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["4.857 mm"]}],
        "analysis": {"problem": "periodic", "settings": ORBIT},
        "sensitivities": ["transmission.crank_length"]})
    study, analysis, axes, _, wanted = point_setup(path)
    name = "mean_transmission_position_um"
    assert analysis.outputs()[name] == "um"
    coords = {"wing.pitch_hinge.width": axes[0].values[0]}
    # its sensitivity is exact: a central difference of the re-solved points agrees
    assert check_against_differences(study, analysis, coords, wanted,
                                     {"drive.frequency": 37.0, "drive.ac": 75.0}) > 0
    outcome = analysis.evaluate(study.device, {}, None, wanted)
    assert set(outcome.sensitivities[name]) == {"transmission.crank_length"}
    # and its value is the report's (the orbit's summary and CSV of points)
    model, solver, _, _ = next(iter(analysis._built.values()))
    p = analysis.settings.bound(study.device).p
    orbit = solver.solve(Drive(37.0, 75.0, 75.0), p, outcome.warm)
    reported = report(model, orbit.drive, p, *orbit_samples(orbit))
    assert outcome.outputs[name] == pytest.approx(reported[name], rel=1e-9)
    assert 0 < reported[name] < 1e3      # um


def test_a_model_declares_the_unit_of_every_output():
    p = ca.SX.sym("p", 1)
    params = SymbolicParameters(p, ("k",), {}, {}, ca.SX.sym("c", 0), ca.SX(0, 1))
    q, qd, V = ca.SX.sym("q", 1), ca.SX.sym("qd", 1), ca.SX.sym("V")
    arguments = dict(kinetic=0.5 * qd[0] ** 2, potential=0.5 * p[0] * q[0] ** 2,
                     generalized_force=V, outputs={"phi": q[0], "lift": qd[0]},
                     reference=ca.SX.zeros(1))
    with pytest.raises(ValueError, match=r"no unit declared for the outputs \['lift'\]"):
        lagrangian_model("bare", ("phi",), (0.1,), q, qd, V, params,
                         output_units={"phi": outputs.ANGLE}, **arguments)
    model = lagrangian_model("declared", ("phi",), (0.1,), q, qd, V, params,
                             output_units={"phi": outputs.ANGLE, "lift": MICRONEWTON},
                             **arguments)
    assert [q.key for q in outputs.point_quantities(model)] == [
        "phi_pp_deg", "mean_lift_uN", "peak_lift_uN", "floquet_max_abs", "closure_error"]


def test_every_unit_label_makes_a_heading_that_reads_back_as_its_key():
    for label, unit in outputs.UNITS.items():
        key = column("wing.pitch_hinge.some_quantity", unit)
        assert outputs.split_key(key) == ("wing.pitch_hinge.some_quantity", unit), label
        assert outputs.heading_of(key) == f"wing.pitch_hinge.some_quantity [{unit.display}]"
    assert outputs.heading_of("mean_lift_uN") == "mean_lift [uN]"
    assert outputs.heading_of("vacuum_phi_magnitude_deg_per_V") == "vacuum_phi_magnitude [deg/V]"
    # a bare key (a ratio, a count, a flag, a label) and a heading stay as they are
    for bare in ("lift_to_weight", "status", "tau", "d(phi_pp)/d(actuator.width) [deg/m]"):
        assert outputs.heading_of(bare) == bare


def test_every_units_display_factor_is_pints():
    """Each declared unit's factor from SI to its display unit, against pint's (an
    independent table of units)."""
    from flapopt.typed_results import PINT_NAMES
    from flapopt.units import ureg

    for label, unit in outputs.UNITS.items():
        si = {"var": "V*A"}.get(unit.si, unit.si)
        factor = ureg.Quantity(1.0, si).to(PINT_NAMES.get(unit.display, unit.display))
        assert factor.magnitude == pytest.approx(unit.factor, rel=1e-12), label


def test_committed_csv_headings_are_name_and_unit():
    """No committed table keeps a unit in a column's name: a heading is `name [unit]`
    (a unit pint reads) or a bare name that carries no unit label."""
    import csv
    import re
    from pathlib import Path

    from flapopt.typed_results import PINT_NAMES
    from flapopt.units import ureg

    results = Path(__file__).resolve().parents[1] / "results"
    tables = sorted(results.glob("*/*.csv"))
    assert len(tables) > 50
    for table in tables:
        with table.open(newline="") as handle:
            header = next(csv.reader(handle))
        for cell in header:
            found = re.fullmatch(r"(.*\S) \[([^\]]+)\]", cell)
            if found:
                name, unit = found.groups()
                ureg.parse_units(PINT_NAMES.get(unit, unit).replace(" ", "*"))
                assert outputs.split_key(name)[1] is None, f"{table}: {cell}"
            else:
                assert outputs.split_key(cell)[1] is None, f"{table}: {cell}"


def test_a_quantitys_description_names_its_member():
    assert outputs.description("mean_lift_uN") == outputs.declared("mean_lift").description
    assert outputs.description("phi_pp_deg") == (
        "phi: " + outputs.declared("{coordinate}_pp").description)
    assert outputs.description("peak_bending_ratio.flexures.A").startswith("flexures.A: ")
    assert outputs.description("harmonic_distortion") is None     # not an orbit's


def test_committed_netcdf_variables_carry_units_and_long_names():
    from pathlib import Path

    import xarray as xr

    results = Path(__file__).resolve().parents[1] / "results"
    datasets = sorted(results.glob("*/*.nc"))
    assert datasets
    for path in datasets:
        with xr.open_dataset(path) as dataset:
            for name, variable in dataset.data_vars.items():
                assert variable.attrs.get("long_name"), f"{path}: {name}"
            mean_lift = dataset.data_vars.get("mean_lift_uN")
            if mean_lift is not None:
                assert mean_lift.attrs["long_name"] == outputs.declared("mean_lift").description
