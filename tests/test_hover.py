"""The whole-device design variables of the hover study (issue 17): a scaled wing and a
resized actuator against closed forms, the weight's exact derivatives against central
differences, the rated field, the optimum's sensitivities against re-optimisation, and the
Pareto front's epsilon constraint."""

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from flapopt.analysis.periodic import Drive
from flapopt.config import load_device_with_overrides
from flapopt.device import Device, derive
from flapopt.models import build_model
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.optimize.solve_limits import SolveLimits

from .conftest import ROOT

REDESIGN = ROOT / "configs" / "devices" / "lf1203_redesign.yaml"
LAYERED_ACTUATOR = {"actuator.mass": None, "actuator.clamped_length": "2.16 mm",
                    "actuator.extra_mass": "11.0 mg"}
#: the transmission's mass from its 250 um SUEX film (Fig. 3.2.3 (c)) and an 18.27 mg frame
FILM_TRANSMISSION = {"transmission.mass": None, "transmission.link_thickness": "250 um",
                     "transmission.frame_mass": "18.27 mg"}
LAYERED = {**LAYERED_ACTUATOR, **FILM_TRANSMISSION}


def device(path: Path = REDESIGN, **overrides) -> Device:
    return Device.from_config(load_device_with_overrides(path, overrides, "test"))


@pytest.mark.parametrize("span_scale, chord_scale", [(1.3, 1.0), (0.7, 1.4), (1.2, 0.6)])
def test_scaled_wing_follows_the_similarity_laws(span_scale, chord_scale):
    """With the root offsets at 0 the planform integrals are pure powers of R and c_bar:
    area and mass s_R s_c, J_yy s_c s_R^3, J_xy s_c^2 s_R^2, J_xx s_c^3 s_R (4.24-4.26),
    added inertias s_c^2 s_R^3, s_c^3 s_R^2, s_c^4 s_R (4.37-4.40, applied to the tabulated
    values), centre of pressure s_R; the weight changes by the wing's mass alone."""
    flat = {"wing.root_offset_x": "0 mm", "wing.root_offset_y": "0 mm"}
    base = device(**flat).derived()
    scaled = device(**flat, **{"wing.planform.span_scale": span_scale,
                               "wing.planform.chord_scale": chord_scale}).derived()
    R, c = span_scale, chord_scale
    expected = {"wing.span": R, "wing.mean_chord": c, "wing.area": R * c, "wing.mass": R * c,
                "wing.inertia_yy": c * R**3, "wing.inertia_xy": c**2 * R**2,
                "wing.inertia_xx": c**3 * R, "wing.added_inertia_yy": c**2 * R**3,
                "wing.added_inertia_xy": c**3 * R**2, "wing.added_inertia_xx": c**4 * R,
                "wing.center_of_pressure_x": R}
    for name, ratio in expected.items():
        assert scaled[name] / base[name] == pytest.approx(ratio, rel=1e-12), name
    # dimensionless planform integrals do not change with the size
    for name in ("wing.flap_second_moment", "wing.chordwise_cp_offset",
                 "wing.chordwise_cp_spread"):
        assert scaled[name] == pytest.approx(base[name], rel=1e-12), name
    gravity = 9.81
    assert scaled["weight"] - base["weight"] == pytest.approx(
        gravity * (scaled["wing.mass"] - base["wing.mass"]), rel=1e-12)


def test_unit_scales_leave_the_tabulated_wing_unchanged():
    """At s_R = s_c = 1 the LF1203 wing (given mass, inertias and added inertias) keeps
    its Table 4.3.4 values exactly."""
    lf1203 = device(ROOT / "configs" / "devices" / "lf1203.yaml").derived()
    assert lf1203["wing.mass"] == pytest.approx(10.44e-6, rel=1e-12)
    assert lf1203["wing.inertia_yy"] == pytest.approx(1738.17e-12, rel=1e-12)
    assert lf1203["wing.added_inertia_xy"] == pytest.approx(-37.29e-12, rel=1e-12)


def test_resized_actuator_mass_from_its_layers():
    """A 3 mm x 10 mm free (+ 2.16 mm clamped) bimorph of 2 x 100 um PZT-5H (7500 kg/m^3)
    on 80 um shim (1600 kg/m^3) weighs its layers plus the stated 11.00 mg."""
    resized = device(**LAYERED_ACTUATOR, **{"actuator.width": "3 mm",
                                            "actuator.free_length": "10 mm",
                                            "actuator.piezo_thickness": "100 um",
                                            "actuator.shim_thickness": "80 um"}).derived()
    layers = 3e-3 * 12.16e-3 * (2 * 100e-6 * 7500 + 80e-6 * 1600)
    assert resized["mass.actuator"] == pytest.approx(layers + 11.0e-6, rel=1e-12)


def test_mechanism_mass_from_its_film():
    """The LF1203 transmission cut from 250 um SUEX (1190 kg/m^3): crank 0.75 mm x
    (5.6 + 2.3)/2 mm, coupler 3.25 mm x 2.3 mm, flexures O, A, B (1.00 x 5.6, 1.00 x 2.3,
    0.25 x 2.3 mm at 24.7 um) plus an 18.27 mg frame weigh the measured m_mech = 21.62 mg
    (Table 4.3.3); the moving links add m_crank r2^2 / 3 + m_coupler r2^2 / 2 about O and
    m_coupler / 2 at the actuator tip, r2 = L_OA + gamma L_O - (1 - gamma) L_A (4.4)."""
    rho, t = 1190.0, 250e-6
    crank = rho * t * 0.75e-3 * (5.6e-3 + 2.3e-3) / 2
    coupler = rho * t * 3.25e-3 * 2.3e-3
    hinges = rho * 24.7e-6 * (1.00e-3 * 5.6e-3 + 1.00e-3 * 2.3e-3 + 0.25e-3 * 2.3e-3)
    film = device(**FILM_TRANSMISSION).derived()
    assert film["mass.mechanism"] == pytest.approx(crank + coupler + hinges + 18.27e-6,
                                                   rel=1e-12)
    assert film["mass.mechanism"] == pytest.approx(21.62e-6, abs=0.005e-6)
    gamma = 0.8517
    r2 = 0.75e-3 + gamma * 1.00e-3 - (1 - gamma) * 1.00e-3
    assert film["transmission.link_inertia"] == pytest.approx(
        crank * r2**2 / 3 + coupler * r2**2 / 2, rel=1e-12)
    assert film["transmission.slider_link_mass"] == pytest.approx(coupler / 2, rel=1e-12)
    given = device().derived()
    assert given["transmission.link_inertia"] == 0.0 == given["transmission.slider_link_mass"]
    from flapopt.schema import ConfigError
    with pytest.raises(ConfigError, match="either mass"):
        device(**{"transmission.link_thickness": "250 um"})


def test_moving_links_enter_the_mass_matrix():
    """The film transmission's links add J_link to M_phiphi and m_link (dx/dphi)^2 through
    the actuator-tip term: M(q) of the flap-pitch model, film minus given mass, equals
    J_link + m_slider,link (dx/dphi)^2 (the pitch rows unchanged)."""
    given, film = device(), device(**FILM_TRANSMISSION)
    q = np.array([math.radians(50.0), math.radians(10.0)])
    mass_matrices = []
    for d in (given, film):
        model = build_model(d, "air", "exact")
        p = model.parameter_vector(d.parameters)
        mass_matrices.append(np.asarray(model.mass_matrix(q, p)))
    phi = ca.SX.sym("phi")
    x_of_phi = model.outputs(ca.vertcat(phi, q[1]), ca.DM.zeros(2), 0.0, p)[
        model.output_names.index("x")]
    dx_dphi = float(ca.Function("dx", [phi], [ca.jacobian(x_of_phi, phi)])(q[0]))
    derived = film.derived()
    difference = mass_matrices[1] - mass_matrices[0]
    expected = derived["transmission.link_inertia"] + derived[
        "transmission.slider_link_mass"] * dx_dphi**2
    assert difference[0, 0] == pytest.approx(expected, rel=1e-10)
    assert np.abs(difference[1:, :]).max() == 0.0 and difference[0, 1] == 0.0
    assert expected > 0


@pytest.mark.parametrize("path", [
    "wing.planform.span_scale", "wing.planform.chord_scale",
    "wing.mass_properties.membrane_thickness", "wing.mass_properties.vein_thickness",
    "actuator.width", "actuator.free_length", "actuator.piezo_thickness",
    "actuator.shim_thickness", "wing.root_offset_x",
    *(f"flexures.{h}.{size}" for h in "OAB" for size in ("thickness", "width", "length")),
    "transmission.crank_length", "transmission.coupler_link_length",
    "transmission.vertical_offset"])
def test_weight_derivative_matches_central_differences(path):
    """d weight / d p by automatic differentiation against (W(p + h) - W(p - h)) / 2h."""
    base = device(**LAYERED)
    names = base.parameter_space.names
    p = ca.SX.sym("p", len(names))
    weight = derive(base.config, {n: p[i] for i, n in enumerate(names)})["weight"]
    gradient = np.asarray(ca.Function("dw", [p], [ca.gradient(weight, p)])(
        base.parameter_space.vector())).ravel()[names.index(path)]
    value = base.parameters[path]
    h = 1e-5 * abs(value)
    def weight_at(v: float) -> float:     # a scale is a plain number, the rest lengths
        return device(**LAYERED, **{path: v if "scale" in path else f"{v!r} m"}
                      ).derived()["weight"]

    central = (weight_at(value + h) - weight_at(value - h)) / (2 * h)
    assert gradient == pytest.approx(central, rel=1e-6, abs=1e-12 * abs(weight_at(value)))
    if path in ("wing.root_offset_x", "transmission.vertical_offset"):
        assert gradient == 0.0   # offsets move no mass
    else:
        assert gradient > 0      # every size adds mass


@pytest.fixture(scope="module")
def lf1203_problem():
    """LF1203 at 75/75 V, pitch-hinge thickness and frequency for lift per weight, with
    the mean-input-power row of the Pareto front."""
    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    model = build_model(d, "air", "linearised")
    p = model.parameter_vector(d.parameters)
    variables = [DesignVariable("wing.pitch_hinge.thickness", 5e-6, 75e-6, 25.74e-6, 25e-6,
                                log=True),
                 DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    limits = Limits(yield_safety_factor=1.0, max_pitch=math.radians(60), power_scale=1e-4)
    problem = DesignProblem(model, variables, "lift_per_weight", limits,
                            providers=d.kind.constraints)
    optimizer = DesignOptimizer(problem, p, Drive(37.0, 75.0, 75.0))
    start = optimizer.start({v.name: v.initial for v in variables}, (25.0, 50.0, 26))
    return problem, optimizer, optimizer.solve(start)


@pytest.mark.parametrize("name", ["environment.air_density", "flexures.A.thickness",
                                  "transmission.crank_length", "actuator.d31"])
def test_optimum_sensitivity_matches_reoptimisation(lf1203_problem, name):
    """The envelope-theorem derivative of the optimal lift-to-weight against the optimum
    re-solved with the parameter moved by +-1e-4 (relative), central difference."""
    problem, optimizer, solution = lf1203_problem
    assert solution.success
    i = problem.model.parameter_names.index(name)
    exact = problem.objective_parameter_gradient(solution)[i]
    h = 1e-4 * abs(solution.p[i])
    objectives = []
    for sign in (1, -1):
        p = optimizer.p_base.copy()
        p[i] += sign * h
        moved = problem.solve(solution.x, p, optimizer.drive)
        assert moved.success, moved.status
        objectives.append(moved.objective)
    central = (objectives[0] - objectives[1]) / (2 * h)
    assert exact == pytest.approx(central, rel=2e-4), name
    assert exact != 0


def test_pitch_hinge_width_does_not_move_the_optimum(lf1203_problem):
    """k_psi ~ w t^3 (B.21) and the hinge thickness is re-optimised: the optimum does not
    depend on the width (independent closed form), so its elasticity vanishes."""
    problem, _, solution = lf1203_problem
    i = problem.model.parameter_names.index("wing.pitch_hinge.width")
    elasticity = (problem.objective_parameter_gradient(solution)[i] * solution.p[i]
                  / solution.objective)
    assert abs(elasticity) < 1e-7


def test_pareto_points_respect_their_power_bound(lf1203_problem):
    """Each epsilon-constraint solve keeps the mean input power at its bound or below, and
    a tighter bound never gives a better objective."""
    from flapopt.problems.optimum_analysis import pareto_front

    problem, optimizer, solution = lf1203_problem
    front = pareto_front(optimizer, solution, 3, 0.5, lambda _: None)
    assert [p["power_fraction"] for p in front] == pytest.approx([1.0, 0.75, 0.5])
    assert all(p["success"] for p in front)
    for point in front[1:]:
        assert point["mean_input_power_uW"] <= point["max_mean_power_uW"] * (1 + 1e-6)
    objectives = [p["objective"] for p in front]
    assert objectives[0] >= objectives[1] >= objectives[2]
    assert objectives[2] < objectives[0]


def test_rated_field_scales_the_voltage_limit():
    """With the piezo thickness a design variable the rating is 300 V x t_p / 135 um: the
    voltage row at t_p = 162 um and 330 V is 330 / 360."""
    d = device(**LAYERED_ACTUATOR)
    model = build_model(d, "air", "linearised")
    p = model.parameter_vector(d.parameters)
    variables = [DesignVariable("actuator.piezo_thickness", 75e-6, 250e-6, 135e-6, 135e-6),
                 DesignVariable("drive.ac", 10.0, 450.0, 300.0, 300.0)]
    limits = Limits(rated_voltage=300.0, rated_voltage_per="actuator.piezo_thickness",
                    buckling_safety_factor=None)
    problem = DesignProblem(model, variables, "lift_per_weight", limits,
                            providers=d.kind.constraints)
    drive = Drive(123.0, 0.0, 300.0)
    x = problem.initial_x({"actuator.piezo_thickness": 162e-6, "drive.ac": 330.0},
                          np.zeros(problem.n_orbit))
    g = np.asarray(problem.evaluate(x, problem.parameters(p, drive))[6]).ravel()
    group = problem.group("voltage")
    assert g[group.start:group.stop] == pytest.approx([330 / 360, 330 / 360], rel=1e-12)


def test_actuator_root_strain_per_force_closed_form():
    """For a cantilever k = 3 EI / L^3, so the root strain per tip force L c / EI is
    3 c / (k L^2): exactly with the model's k_act (3.6), and with LF1203's tabulated
    k_act = 658.83 N/m (Table 4.3.2, which the model reproduces to 0.3 %), L = 13.84 mm
    and c = 135 + 115/2 um, 4.58e-3 per newton."""
    derived = device(ROOT / "configs" / "devices" / "lf1203.yaml").derived()
    c, L = 135e-6 + 115e-6 / 2, 13.84e-3
    assert derived["actuator.root_strain_per_force"] == pytest.approx(
        3 * c / (derived["actuator.stiffness"] * L**2), rel=1e-12)
    assert derived["actuator.root_strain_per_force"] == pytest.approx(
        3 * c / (658.83 * L**2), rel=5e-3)


def test_actuator_strain_limit_holds_on_the_verified_orbit():
    """LF1203 with frequency and AC voltage free (up to 75 V): the free optimum drives at
    75 V; a strain limit at 80 % of its peak root strain binds (solved warm from the free
    optimum), and the re-solved orbit of the new optimum keeps
    |F_act| L c / EI within it (dense samples between the mesh points within 1 %)."""
    from flapopt.analysis.orbit_report import evaluate_outputs, orbit_samples

    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    model = build_model(d, "air", "linearised")
    p = model.parameter_vector(d.parameters)
    per_force = d.derived()["actuator.root_strain_per_force"]
    variables = [DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0),
                 DesignVariable("drive.ac", 10.0, 75.0, 75.0, 75.0)]

    def optimizer_with(limits: Limits) -> DesignOptimizer:
        problem = DesignProblem(model, variables, "lift_per_weight", limits,
                                providers=d.kind.constraints)
        return DesignOptimizer(problem, p, Drive(37.0, 75.0, 75.0))

    def peak_strain(opt: DesignOptimizer, sol) -> float:
        orbit = opt.orbit_of(sol)
        assert orbit.converged
        _, dense = orbit_samples(orbit)
        force = evaluate_outputs(opt.model, dense, orbit.drive, orbit.p)["actuator_force"]
        return float(np.max(np.abs(force))) * per_force

    base = dict(yield_safety_factor=1.0, max_pitch=math.radians(60))
    free = optimizer_with(Limits(**base))
    solution = free.solve(free.start({v.name: v.initial for v in variables},
                                     (25.0, 50.0, 26)))
    assert solution.success and solution.values["drive.ac"] == pytest.approx(75.0, rel=1e-6)
    free_peak = peak_strain(free, solution)
    limited = optimizer_with(Limits(**base, max_actuator_strain=0.8 * free_peak))
    result = limited.problem.solve(solution.x, p, free.drive)
    assert result.success, result.status
    assert "actuator.strain" in {c["constraint"] for c in result.active_constraints}
    assert result.objective < solution.objective
    # verification checks every limit at the mesh points of the re-solved orbit: the
    # limited optimum keeps them; the free one exceeds the strain limit by up to
    # 1 / 0.8 - 1 = 25 % (its peak between the mesh points set the limit)
    checks, _ = limited.verify(result)
    assert checks["verified"] and checks["constraint_violations"] == []
    checks, _ = limited.verify(solution)
    assert not checks["verified"]
    [violation] = checks["constraint_violations"]
    assert violation["constraint"] == "actuator.strain"
    assert 0.2 < violation["excess"] <= 0.25 + 1e-9
    assert peak_strain(limited, result) <= 0.8 * free_peak * 1.01


def test_solve_limits_stop_a_solve_and_say_which():
    """An iteration budget stops that one solve after exactly that many IPOPT iterations
    (Maximum_Iterations_Exceeded, not a success) and a time limit at its wall time
    (Maximum_WallTime_Exceeded), each saying which stopped it; the same NLP then solves
    without limits to its optimum, and a budget it does not reach changes nothing."""
    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    model = build_model(d, "air", "linearised")
    variables = [DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    problem = DesignProblem(model, variables, "lift_per_weight", Limits(),
                            providers=d.kind.constraints)
    optimizer = DesignOptimizer(problem, model.parameter_vector(d.parameters),
                                Drive(37.0, 75.0, 75.0))
    start = {"drive.frequency": 30.0}
    timed = optimizer.solve_from(start, None, SolveLimits(seconds=1e-4))
    assert timed.status == "Maximum_WallTime_Exceeded" and not timed.success
    assert timed.stopped_by == "time_limit"
    budgeted = optimizer.solve_from(start, None, SolveLimits(iterations=2))
    assert budgeted.status == "Maximum_Iterations_Exceeded" and not budgeted.success
    assert budgeted.stopped_by == "iteration_budget" and budgeted.iterations == 2
    free = optimizer.solve_from(start, None)
    assert free.success and free.stopped_by is None and free.iterations > 2
    roomy = optimizer.solve_from(start, None, SolveLimits(iterations=free.iterations,
                                                          seconds=600.0))
    assert roomy.success and roomy.stopped_by is None
    np.testing.assert_array_equal(roomy.x, free.x)


def test_tied_variable_sets_every_parameter_it_names():
    """One variable for the thickness of hinges O, A and B (one exposure dose): the NLP's
    parameter vector and the optimizer's carry the same value in all three, and the
    sensitivities leave all three out (they are designed)."""
    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    model = build_model(d, "air", "linearised")
    p0 = model.parameter_vector(d.parameters)
    tied = ("flexures.A.thickness", "flexures.B.thickness")
    variables = [DesignVariable("flexures.O.thickness", 20e-6, 40e-6, 30e-6, 30e-6,
                                log=True, tied=tied),
                 DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    problem = DesignProblem(model, variables, "lift_per_weight", Limits(),
                            providers=d.kind.constraints)
    optimizer = DesignOptimizer(problem, p0, Drive(37.0, 75.0, 75.0))
    names = model.parameter_names
    p = optimizer.parameters_of({"flexures.O.thickness": 31e-6, "drive.frequency": 40.0})
    assert [p[names.index(n)] for n in ("flexures.O.thickness", *tied)] == [31e-6] * 3
    start = optimizer.start({"flexures.O.thickness": 31e-6, "drive.frequency": 37.0},
                            (25.0, 50.0, 26))
    outputs = problem.evaluate(start.x0, problem.parameters(p0, optimizer.drive))
    p_nlp = np.asarray(outputs[4]).ravel()
    for name in ("flexures.O.thickness", *tied):
        assert p_nlp[names.index(name)] == pytest.approx(31e-6, rel=1e-12)
    assert variables[0].paths == ("flexures.O.thickness", *tied)


@pytest.mark.parametrize("tied, message", [
    (["flexures.Q.thickness"], "settings.design.0.tied.0: 'flexures.Q.thickness' is not a"),
    (["wing.pitch_hinge.width", "flexures.A.thickness"], None),
    (["flexures.A.width"], None),
    (["drive.ac"], "settings.design.0.tied.0"),
    (["flexures.O.thickness"], "designed twice"),
])
def test_bad_tied_variable_names_the_field(tied, message):
    from flapopt.problems.design_settings import Settings, design_variables

    from flapopt.schema import ConfigError

    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    settings = Settings.model_validate({
        "frequency": "37 Hz", "drive": {"dc": "75 V", "ac": "75 V"}, "process": "suex",
        "design": [{"path": "flexures.O.thickness", "lower": "20 um", "upper": "40 um",
                    "tied": tied}]})
    if message is None:   # same unit (m) as the thickness: accepted
        (variable,) = design_variables(settings, d, "s.yaml")
        assert variable.tied == tuple(tied)
        return
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        design_variables(settings, d, "s.yaml")


def test_tied_parameter_must_share_the_unit():
    from flapopt.problems.design_settings import Settings, design_variables

    from flapopt.schema import ConfigError

    d = device(ROOT / "configs" / "devices" / "lf1203.yaml")
    settings = Settings.model_validate({
        "frequency": "37 Hz", "drive": {"dc": "75 V", "ac": "75 V"},
        "design": [{"path": "flexures.O.thickness", "lower": "20 um", "upper": "40 um",
                    "tied": ["environment.air_density"]}]})
    with pytest.raises(ConfigError, match=r"tied\.0: environment\.air_density is in kg/m"):
        design_variables(settings, d, "s.yaml")


def test_a_start_that_cannot_assemble_is_skipped_and_says_why():
    """A multi-start draw whose slider-rocker violates (4.1) has no orbit (r1_0 of (4.3) is
    the root of a negative number): it is skipped before any sweep, and its status names
    the undefined quantity and the violated design-only group. The assembly and voltage
    rows depend on the design alone, the orbit and pitch rows do not."""
    from flapopt.problems.optimize import _start_status

    d = device()
    model = build_model(d, "air", "exact")
    variables = [DesignVariable("transmission.vertical_offset", 0.1e-3, 6e-3, 0.77e-3,
                                0.77e-3),
                 DesignVariable("drive.frequency", 100.0, 300.0, 200.0, 200.0)]
    limits = Limits(rated_voltage=300.0, max_pitch=math.radians(60))
    problem = DesignProblem(model, variables, "lift_per_weight", limits,
                            providers=d.kind.constraints)
    design_only = {g.name: g.design_only for g in problem.groups}
    assert design_only["assembly"] and design_only["voltage"]
    assert not design_only["orbit"] and not design_only["pitch"]
    optimizer = DesignOptimizer(problem, model.parameter_vector(d.parameters),
                                Drive(200.0, 0.0, 300.0))
    apart = {"transmission.vertical_offset": 5e-3, "drive.frequency": 200.0}
    assert problem.design_violations(apart, optimizer.p_base, optimizer.drive) == ["assembly"]
    assert "transmission.r1_0" in optimizer.undefined_quantities(apart)
    assert optimizer.solve_from(apart, (100.0, 300.0, 5)) is None
    status = _start_status(optimizer, apart, None)
    assert status.startswith("undefined_start: ") and status.endswith("violates assembly")
    assert optimizer.undefined_quantities({**apart, "transmission.vertical_offset": 0.77e-3}) == []
