"""Robust design (`robust:` of the optimize kind): the schema's refusals, the back-off's
sigma against central differences of independent Newton solves and against a
Monte-Carlo at small tolerances, a backed-off optimum k sigma inside its limits, and the
Monte-Carlo verification's yield against an independent count."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from flapopt.problems import KINDS, robust
from flapopt.problems import tolerance_draws as draws
from typer.testing import CliRunner

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import Drive
from flapopt.cli import app
from flapopt.models import build_model
from flapopt.optimize.backoff import LimitSpread, iterate_backoff
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.study import load_study

from .conftest import ROOT

STUDY = ROOT / "configs" / "studies" / "lf1203_robust.yaml"
DRIVE = Drive(37.0, 75.0, 75.0)
#: the pitch tighter than the study's, so that the nominal optimum sits on it
LIMITS = Limits(yield_safety_factor=1.5, max_pitch=math.radians(20), min_mean_lift=5e-6)
#: (path, sigma) of three tolerances; the first two correlated (0.6) in the covariance
TOLERANCES = [("wing.pitch_hinge.thickness", 1e-6), ("flexures.O.width", 10e-6),
              ("transmission.initial_flap_angle", math.radians(2))]
COVARIANCE = np.array([[1.0, 0.6, 0.0], [0.6, 1.0, 0.0], [0.0, 0.0, 1.0]])


def _study(tmp_path: Path, edit=None, devices: int = 100) -> Path:
    data = yaml.safe_load(STUDY.read_text())
    data["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    data["settings"]["mesh"] = {"intervals": 16, "degree": 4}
    data["settings"]["robust"]["verify"] = {"devices": devices, "seed": 7,
                                            "allow_fewer": True}
    if edit:
        edit(data)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _robust(**changes):
    def edit(data):
        data["settings"]["robust"].update(changes)
    return edit


def _tolerance(index: int, **changes):
    def edit(data):
        data["settings"]["robust"]["tolerances"][index].update(changes)
    return edit


@pytest.mark.parametrize("edit, field, words", [
    (_tolerance(0, path="flexures.O.thicknes"), "settings.robust.tolerances.0.path",
     "not a numeric parameter"),
    (_tolerance(1, half_width="1 um"), "settings.robust.tolerances.1", "takes `sigma`"),
    (_tolerance(2, sigma="1 s"), "settings.robust.tolerances.2.sigma", ""),
    (_tolerance(0, path="drive.frequency"), "settings.robust.tolerances.0.path",
     "drive setting"),
    (_robust(method="scenarios"), "settings.robust.scenarios", "needs"),
    (_robust(method="scenarios", scenarios={"sampling": "sobol", "devices": 6}),
     "settings.robust.scenarios.devices", "power of two"),
    (_robust(method="scenarios", scenarios={"sampling": "sobol", "devices": 8},
             objective="mean_minus_sigma"), "settings.robust.objective", "backoff"),
    (_robust(sigma_weight=2), "settings.robust.sigma_weight", "mean_minus_sigma"),
    (_robust(recourse=["drive.frequency"]), "settings.robust.recourse", "method: scenarios"),
    (_robust(method="scenarios", scenarios={"sampling": "sobol", "devices": 8},
             recourse=["drive.ac"]), "settings.robust.recourse.0", "not a design variable"),
    (lambda d: (_robust(method="scenarios", scenarios={"sampling": "sobol", "devices": 8},
                        recourse=["drive.frequency"])(d),
                d["settings"]["design"].append({"path": "drive.frequency", "lower": "30 Hz",
                                                "upper": "45 Hz"})),
     "settings.robust.verify.tune", "recourse"),
    (_robust(verify={"devices": 1000, "tune": [{"path": "drive.frequency",
                                                 "lower": "38 Hz", "upper": "45 Hz"}]}),
     "settings.robust.verify.tune.variables.0", "outside"),
    (_robust(confidence=1.2), "settings.robust.confidence", ""),
    (_robust(relaxation=0), "settings.robust.relaxation", ""),
    (_robust(verify={"devices": 100}), "settings.robust.verify.devices", "at least 1000"),
    (_robust(correlations=[{"tolerances": ["film", "flexures.O.width"],
                            "matrix": [[1, 0.5], [0.5, 1]]}]),
     "settings.robust.correlations.0.tolerances.0", "no tolerance is named"),
    (_robust(confidence={"default": 0.9, "pitchh": 0.8}), "settings.robust.confidence.pitchh",
     "not a limit"),
    (lambda d: d["settings"].update(sensitivities=True), "settings.sensitivities",
     "robust"),
])
def test_robust_settings_are_refused_naming_the_field(tmp_path, edit, field, words):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(_study(tmp_path, edit)), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert field in result.output and words in result.output, result.output
    assert not out.exists()


@pytest.fixture(scope="module")
def lf1203_design(lf1203):
    """LF1203 at 37 Hz, 75/75 V: the pitch-hinge thickness and flexure O's width for
    lift per weight under the study's limits, on a coarse mesh; the nominal optimum."""
    model = build_model(lf1203, "air", "linearised")
    p = model.parameter_vector(lf1203.parameters)
    variables = [DesignVariable("wing.pitch_hinge.thickness", 20e-6, 75e-6, 25.74e-6,
                                25e-6, log=True),
                 DesignVariable("flexures.O.width", 0.5e-3, 6e-3, 5.6e-3, 5.6e-3, log=True)]
    problem = DesignProblem(model, variables, "lift_per_weight", LIMITS,
                            mesh=CollocationMesh(16, 4), providers=lf1203.kind.constraints)
    optimizer = DesignOptimizer(problem, p, DRIVE)
    start = optimizer.start({v.name: v.initial for v in variables}, None)
    solution = optimizer.solve(start)
    assert solution.success, solution.status
    names = model.parameter_names
    D = np.zeros((len(names), len(TOLERANCES)))
    for j, (path, sigma) in enumerate(TOLERANCES):
        D[names.index(path), j] = sigma
    spread = LimitSpread(problem, lf1203.kind.constraints, D, COVARIANCE)
    return problem, optimizer, solution, spread, D


def _limit_rows(spread, p, z):
    """The limit rows of the fixed device p at the study's drive, its orbit re-solved by
    Newton from z (phi_hi, phi_lo at the new orbit's extremes)."""
    fixed = spread.fixed
    orbit = fixed.solver.solve(DRIVE, p, z)
    assert orbit.converged, orbit.status
    return np.asarray(fixed.evaluate(fixed.initial_x({}, orbit.z),
                                     fixed.parameters(p, DRIVE))[6]).ravel()


def test_backoff_sigma_is_exact_against_central_differences(lf1203_design):
    problem, _, solution, spread, D = lf1203_design
    _, S = spread.sensitivities(solution.p, DRIVE, solution.z)
    step = 1e-3       # of each tolerance's sigma: the orbits re-solved on their own
    fd = np.column_stack([(_limit_rows(spread, solution.p + step * D[:, j], solution.z)
                           - _limit_rows(spread, solution.p - step * D[:, j], solution.z))
                          / (2 * step) for j in range(D.shape[1])])
    checked = 0
    for grp in problem.groups[1:]:
        rows = slice(grp.start, grp.stop)
        scale = np.max(np.abs(fd[rows]))
        if scale == 0:      # assembly: not moved by these tolerances
            assert np.max(np.abs(S[rows])) == 0
            continue
        assert np.max(np.abs(S[rows] - fd[rows])) <= 1e-5 * scale, grp.name
        checked += 1
    assert checked >= 5
    # sigma^2 = s^T Sigma s with the correlated covariance, from the differences
    expected = np.sqrt(np.einsum("ij,jk,ik->i", fd, COVARIANCE, fd))
    sigma = spread.sigma(solution.p, DRIVE, solution.z)
    lift = problem.group("min_lift").start
    assert sigma[lift] == pytest.approx(expected[lift], rel=1e-5)


def test_backoff_sigma_matches_a_monte_carlo_at_small_tolerances(lf1203_design):
    """At 1/20 of the tolerances the devices' spread of the lift floor's row and of the
    largest pitch row is first order: the Monte-Carlo standard deviation of 1500
    correlated devices agrees with sigma within 5 % (its own sampling error ~2 %)."""
    problem, _, solution, spread, D = lf1203_design
    small = D / 20
    sigma = spread.sigma(solution.p, DRIVE, solution.z) / 20
    rows = [problem.group("min_lift").start]   # a lift floor of 5 uN
    pitch = problem.group("pitch")
    g0 = _limit_rows(spread, solution.p, solution.z)
    rows.append(pitch.start + int(np.argmax(np.abs(g0[pitch.start:pitch.stop]))))
    rng = np.random.default_rng(11)
    L = np.linalg.cholesky(COVARIANCE)
    values = np.array([_limit_rows(spread, solution.p + small @ (L @ e), solution.z)[rows]
                       for e in rng.standard_normal((1500, D.shape[1]))])
    assert np.std(values, axis=0, ddof=1) == pytest.approx(sigma[rows], rel=0.05)


def _objective(spread, p, z):
    """The objective of the fixed device p at the study's drive, its orbit re-solved."""
    fixed = spread.fixed
    orbit = fixed.solver.solve(DRIVE, p, z)
    assert orbit.converged, orbit.status
    return float(fixed.evaluate(fixed.initial_x({}, orbit.z), fixed.parameters(p, DRIVE))[0])


def test_objective_sigma_is_exact_and_matches_a_monte_carlo(lf1203_design):
    """s_f = df/de against central differences of independent Newton solves, and at 1/20
    of the tolerances sigma_f against the standard deviation of the objective over 1500
    correlated devices within 5 % (its sampling error ~2 %)."""
    _, _, solution, spread, D = lf1203_design
    s_f = spread.objective_sensitivity(solution.p, DRIVE, solution.z)
    step = 1e-3
    fd = np.array([(_objective(spread, solution.p + step * D[:, j], solution.z)
                    - _objective(spread, solution.p - step * D[:, j], solution.z)) / (2 * step)
                   for j in range(D.shape[1])])
    np.testing.assert_allclose(s_f, fd, rtol=0, atol=1e-5 * np.max(np.abs(fd)))
    sigma = spread.objective_sigma(solution.p, DRIVE, solution.z)
    assert sigma == pytest.approx(float(np.sqrt(fd @ COVARIANCE @ fd)), rel=1e-5)
    rng = np.random.default_rng(13)
    L = np.linalg.cholesky(COVARIANCE)
    values = [_objective(spread, solution.p + (D / 20) @ (L @ e), solution.z)
              for e in rng.standard_normal((1500, D.shape[1]))]
    assert np.std(values, ddof=1) == pytest.approx(sigma / 20, rel=0.05)


def test_backed_off_optimum_holds_its_limits_k_sigma_inside(lf1203_design):
    problem, optimizer, nominal, spread, _ = lf1203_design
    # 70 % on the pitch (k = 1.2816 for 90 % leaves no feasible design in these bounds)
    k = {"pitch": 0.5244, "flexures.B.bending": 1.2816, "min_lift": 0.2533}
    assert any(a["constraint"] == "pitch" for a in nominal.active_constraints)
    result = iterate_backoff(problem, spread, nominal, optimizer.p_base, DRIVE, k,
                             max_iterations=10, change=0.01)
    assert result.converged and result.solution.success
    solution = result.solution
    g = np.asarray(problem.evaluate(solution.x, solution.parameters)[6]).ravel()
    sigma = spread.sigma(solution.p, DRIVE, solution.z)    # at the robust design itself
    tightest = np.inf
    for name, factor in k.items():
        grp = problem.group(name)
        rows = slice(grp.start, grp.stop)
        margin = np.minimum(grp.upper - g[rows], g[rows] - grp.lower)
        # within 1 % of the back-off (the iteration's change) and IPOPT's tolerance
        assert np.all(margin >= factor * sigma[rows] * 0.99 - 1e-7), name
        tightest = min(tightest, float(np.min(margin - factor * sigma[rows])))
    assert abs(tightest) < 0.01 * np.max(sigma), "no backed-off limit binds"
    # the nominal optimum violates that back-off: the robust design gives up objective
    g0 = np.asarray(problem.evaluate(nominal.x, nominal.parameters)[6]).ravel()
    sigma0 = spread.sigma(nominal.p, DRIVE, nominal.z)
    pitch = problem.group("pitch")
    worst = pitch.start + int(np.argmax(np.abs(g0[pitch.start:pitch.stop])))
    assert 1 - abs(g0[worst]) < k["pitch"] * sigma0[worst]
    assert result.solution.objective < nominal.objective


def test_a_relaxed_backoff_reaches_the_plain_iterations_fixed_point(lf1203_design):
    """relaxation 0.5 takes half of each step to k sigma: the same fixed point (each
    backed-off row held k sigma inside at its own solution, to the 1 % change), so the
    same robust optimum, in more solves."""
    problem, optimizer, nominal, spread, _ = lf1203_design
    k = {"pitch": 0.5244, "flexures.B.bending": 1.2816, "min_lift": 0.2533}
    plain, relaxed = (iterate_backoff(problem, spread, nominal, optimizer.p_base, DRIVE, k,
                                      max_iterations=20, change=0.01, relaxation=r)
                      for r in (1.0, 0.5))
    assert plain.converged and relaxed.converged
    assert len(relaxed.steps) > len(plain.steps)
    solution = relaxed.solution
    g = np.asarray(problem.evaluate(solution.x, solution.parameters)[6]).ravel()
    sigma = spread.sigma(solution.p, DRIVE, solution.z)
    for name, factor in k.items():
        grp = problem.group(name)
        rows = slice(grp.start, grp.stop)
        margin = np.minimum(grp.upper - g[rows], g[rows] - grp.lower)
        assert np.all(margin >= factor * sigma[rows] * 0.99 - 1e-7), name
    assert relaxed.solution.objective == pytest.approx(plain.solution.objective, rel=1e-3)


def _wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    centre = (k + z * z / 2) / (n + z * z)
    half = z / (n + z * z) * math.sqrt(k * (n - k) / n + z * z / 4)
    return centre - half, centre + half


def test_verification_yield_and_interval_against_an_independent_count(tmp_path, lf1203):
    """The study end to end (coarse mesh, 120 devices); every device re-counted here:
    parameters put into the model's vector by name (not through the device schema), the
    orbit by Newton, the lift floor from the mean lift and the pitch from |psi| at the
    mesh points, the orbit's stability from its monodromy matrix."""
    def lower_confidence(data):
        data["settings"]["robust"]["confidence"] = {"default": 0.9, "min_lift": 0.6}

    path = _study(tmp_path, lower_confidence, devices=120)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    # the three designs' plans keep no checkpoint (an optimize study runs whole)
    assert "checkpoint" not in result.output
    summary = json.loads((out / "summary.json").read_text())
    mc = summary["robust"]["verification"]
    assert mc["devices"] == 120 and "robust_limits.csv" in {p.name for p in out.iterdir()}
    study = load_study(path, KINDS)
    tolerances, correlations = robust.tolerances_of(study)
    variates = draws.monte_carlo(tolerances, correlations, 120, 7)
    model = build_model(lf1203, "air", "linearised")
    names = model.parameter_names
    solver = DesignProblem(model, [], "lift_per_weight", Limits(),
                           mesh=CollocationMesh(16, 4)).solver
    psi = model.coordinates.index("psi")
    for name in ("robust", "nominal"):
        design = (summary["design"] if name == "robust"
                  else summary["robust"]["nominal"]["design"])
        p0 = model.parameter_vector(lf1203.parameters)
        for path, value in design.items():
            for q in [path, *summary["tied"].get(path, [])]:
                p0[names.index(q)] = value
        start = solver.solve_from_rest(DRIVE, p0, np.asarray(
            model.reference_coordinates(p0)).ravel())
        lift_ok = pitch_ok = stable = 0
        every = 0
        for e in variates:
            p = p0.copy()
            for t, value in zip(tolerances, e, strict=True):
                for q, width in zip(t.paths, t.width, strict=True):
                    p[names.index(q)] += width * value
            orbit = solver.solve(DRIVE, p, start.z)
            if not orbit.converged:
                continue
            lift = report(model, DRIVE, p, *orbit_samples(orbit))["mean_lift_uN"]
            peak = np.max(np.abs(model.coordinate_scales[psi]
                                 * orbit.z.reshape(-1, 2 * model.n)[:, psi]))
            floquet = np.max(np.abs(np.linalg.eigvals(solver.monodromy(orbit))))
            ok = (lift >= 10.0 * (1 - 1e-6), peak <= math.radians(60) * (1 + 1e-6),
                  floquet < 1)
            lift_ok, pitch_ok, stable = lift_ok + ok[0], pitch_ok + ok[1], stable + ok[2]
            every += all(ok)
        tally = mc[name]
        assert tally["limits"]["min_lift"]["met"] == lift_ok
        assert tally["limits"]["pitch"]["met"] == pitch_ok
        assert tally["stable"]["met"] == stable
        bending = [v["met"] for k, v in tally["limits"].items() if k.endswith("bending")]
        assert bending and min(bending) == 120   # the hinges hold in every device here
        assert tally["yield"]["met"] == every
        assert tally["yield"]["interval_95"] == pytest.approx(_wilson(every, 120), rel=1e-9)


def test_scenarios_of_identical_devices_reach_the_nominal_optimum(lf1203_design, lf1203):
    """Two scenarios with no offset are the one device twice: the scenario NLP reaches the
    nominal optimum's design and objective, and its nominal-device solution is that
    optimum's."""
    from flapopt.optimize.scenario_design import nominal_device_solution, solve_scenarios

    problem, optimizer, nominal, _, _ = lf1203_design
    offsets = np.zeros((2, len(problem.model.parameter_names)))
    start = dict(nominal.values)
    design = solve_scenarios(problem, lf1203.kind.constraints, optimizer.p_base, DRIVE,
                             nominal, offsets)
    assert design.solution.success, design.solution.status
    for name, value in start.items():
        assert design.solution.values[name] == pytest.approx(value, rel=1e-6), name
    assert design.solution.objective == pytest.approx(nominal.objective, rel=1e-8)
    np.testing.assert_allclose(design.solution.objectives, nominal.objective, rtol=1e-8)
    alone = nominal_device_solution(problem, optimizer.p_base, DRIVE, design.solution.values,
                                    nominal.z, "", True, 0, 0.0)
    assert alone.objective == pytest.approx(nominal.objective, rel=1e-8)
    assert alone.mean_lift == pytest.approx(nominal.mean_lift, rel=1e-8)


def test_sigma_points_and_sobol_scenarios_have_the_tolerances_spread():
    """The 2m + 1 sigma points: the nominal and +- k L_j, so that their second moment
    over the 2m others is k^2 Sigma / m exactly; the Sobol' variates are N(0, 1) and
    U(-1, 1) to within the draw (256 points)."""
    from flapopt.optimize.scenario_design import sigma_points, sobol_variates

    points = sigma_points(COVARIANCE, 1.5)
    assert points.shape == (7, 3) and np.all(points[0] == 0)
    m = COVARIANCE.shape[0]
    np.testing.assert_allclose(points[1:].T @ points[1:] / (2 * m), 1.5**2 * COVARIANCE / m,
                               atol=1e-12)
    draw = sobol_variates(256, ["normal", "normal", "uniform"], 3)
    assert np.abs(draw[:, :2].mean(axis=0)).max() < 0.02
    assert draw[:, :2].var(axis=0) == pytest.approx(1.0, abs=0.03)
    assert draw[:, 2].min() >= -1 and draw[:, 2].max() <= 1
    assert draw[:, 2].var() == pytest.approx(1 / 3, abs=0.01)


def test_tuned_verification_checks_each_device_at_its_own_drive(tmp_path, lf1203):
    """With verify.tune each device's frequency is chosen by its own drive NLP within
    30-45 Hz; its limits are counted there: the lift floor and the pitch re-checked here
    at the tuned frequency of robust_devices.csv, the orbit solved by Newton."""
    import csv

    def tuned(data):
        data["settings"]["robust"]["confidence"] = {"default": 0.9, "min_lift": 0.6}
        data["settings"]["robust"]["verify"].update(
            devices=12, tune=[{"path": "drive.frequency", "lower": "30 Hz",
                               "upper": "45 Hz"}])

    path = _study(tmp_path, tuned)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    mc = summary["robust"]["verification"]
    assert "tuned" in mc["drive"]
    rows = [r for r in csv.DictReader((out / "robust_devices.csv").open())
            if r["design"] == "robust"]
    assert len(rows) == 12 and mc["robust"]["tuned"] == sum(
        float(r["tuned [1]"]) == 1.0 for r in rows) >= 10
    frequencies = np.array([float(r["tuned_frequency [Hz]"]) for r in rows])
    assert np.all((frequencies >= 30) & (frequencies <= 45)) and np.ptp(frequencies) > 0.1
    model = build_model(lf1203, "air", "linearised")
    names = model.parameter_names
    solver = DesignProblem(model, [], "lift_per_weight", Limits(),
                           mesh=CollocationMesh(16, 4)).solver
    psi = model.coordinates.index("psi")
    study = load_study(path, KINDS)
    tolerances, _ = robust.tolerances_of(study)
    design = summary["design"]
    for row in rows[:4]:
        p = model.parameter_vector(lf1203.parameters)
        for name, value in design.items():
            for q in [name, *summary["tied"].get(name, [])]:
                p[names.index(q)] = value
        for t in tolerances:
            for q, unit in zip(t.paths, t.units, strict=True):
                p[names.index(q)] = float(row[f"{q} [{unit or '1'}]"])
        drive = Drive(float(row["tuned_frequency [Hz]"]), 75.0, 75.0)
        orbit = solver.solve_from_rest(drive, p, np.asarray(
            model.reference_coordinates(p)).ravel())
        assert orbit.converged
        lift = report(model, drive, p, *orbit_samples(orbit))["mean_lift_uN"]
        peak = np.max(np.abs(model.coordinate_scales[psi]
                             * orbit.z.reshape(-1, 2 * model.n)[:, psi]))
        assert float(row["meets.min_lift [1]"]) == float(lift >= 10.0 * (1 - 1e-6))
        assert float(row["meets.pitch [1]"]) == float(peak <= math.radians(60) * (1 + 1e-6))
        assert float(row["mean_lift [uN]"]) == pytest.approx(lift, rel=1e-6)
