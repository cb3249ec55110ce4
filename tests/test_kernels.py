"""The design NLP's derivatives from per-interval kernels against the NLP expanded to one
SX graph and differentiated whole (the reference): g, the Jacobian, the gradient and the
Hessian of the Lagrangian at random points, for one and two scenarios, with every limit
of the hover study; IPOPT's path and the optimum's sensitivities the same; and the scope
of constraint rows checked (a row that couples mesh points is refused)."""

import dataclasses

import casadi as ca
import numpy as np
import pytest
from flapopt.problems import KINDS
from flapopt.problems.design_settings import design_variables, limits_of

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.optimize.constraints import ConstraintError, Limits, Rows
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.expanded import ExpandedForm
from flapopt.optimize.kernels import KernelForm
from flapopt.optimize.nlp import DesignProblem
from flapopt.study import load_study

from .conftest import ROOT
from .oscillator import oscillator

TOLERANCE = 1e-10


def reference_derivatives(form: ExpandedForm) -> ca.Function:
    """(x, P, sigma, lam) -> g, J, f, grad f, triu H of the expanded NLP, by CasADi's AD of
    the whole SX graph."""
    x, P, f, g = form.lagrangian_symbols()
    sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", g.shape[0])
    return ca.Function("reference", [x, P, sigma, lam],
                       [g, ca.jacobian(g, x), f, ca.gradient(f, x),
                        ca.triu(ca.hessian(sigma * f + ca.dot(lam, g), x)[0])])


def kernel_derivatives(form: KernelForm, x, P, sigma, lam) -> list[np.ndarray]:
    g, J = form.jac_g(x, P)
    f, gradient = form.grad_f(x, P)
    H = form.hess_lag(x, P, sigma, lam)
    return [np.asarray(ca.DM(v).full()) for v in (g, J, f, gradient, H)]


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| over the largest entry of the reference b."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def random_points(form, bounds, base_z, rng, count):
    """Decision vectors with the design uniform within its bounds (each scenario's
    recourse drawn on its own), the orbit about a solved one (scaled states perturbed by
    10 %) and the flap bounds about its extremes."""
    layout = form.layout
    for _ in range(count):
        x = np.empty(layout.size)
        for k in range(layout.scenarios):
            x[layout.design(k)] = [rng.uniform(lo, hi) for lo, hi in bounds]
            x[layout.orbit(k)] = base_z * (1 + 0.1 * rng.normal(size=base_z.size))
            x[layout.extras(k)] = rng.normal(size=2)
        yield x


@pytest.fixture(scope="module")
def hover_case():
    """The hover study's model, 24 design variables and every limit (with floors on lift
    and lift-to-weight and the mean-power row added), on a 5 x 3 mesh."""
    study = load_study(ROOT / "configs" / "studies" / "hover.yaml", KINDS)
    s, device = study.settings, study.device
    variables = design_variables(s, device, str(study.path))
    limits = dataclasses.replace(limits_of(s, device, variables), min_mean_lift=1e-6,
                                 min_lift_to_weight=0.5, power_scale=1e-4)
    bound = s.bound(device)
    mesh = CollocationMesh(5, 3)
    solver = PeriodicOrbitSolver(bound.model, mesh)
    drive = Drive(s.frequency, s.drive.dc, s.drive.ac)
    orbit = solver.solve_from_rest(drive, bound.p, bound.reference)
    assert orbit.converged, orbit.status
    return bound, variables, limits, solver, drive, orbit.z, device.kind.constraints


@pytest.mark.parametrize("scenarios, objective, recourse, offsets, linear",
                         [(1, "lift_per_weight", (), False, False),
                          (2, "lift_per_weight", (), False, False),
                          (2, "lift_per_power", (), False, False),
                          (2, "lift_per_weight", ("drive.frequency", "drive.ac"), False, False),
                          (2, "lift_per_weight", ("drive.frequency",), True, False),
                          (1, "lift_per_weight", (), False, True)])
def test_kernel_derivatives_equal_the_expanded_nlp_at_random_points(hover_case, scenarios,
                                                                    objective, recourse,
                                                                    offsets, linear):
    """With recourse, each scenario's own frequency and amplitude (issue 27) enter its
    kernels' design vector in place of the shared ones; with offsets, each scenario's
    designed parameters are the design's values plus its own offsets (random, a few per
    cent of the base device's, at every parameter: those not designed unused); with a
    linear objective term, f + c^T u / scale (c random)."""
    bound, variables, limits, solver, drive, z, providers = hover_case
    model, mesh = bound.model, solver.mesh
    own = [j for j, v in enumerate(variables) if v.name in recourse]
    assert len(own) == len(recourse)
    kernels = KernelForm(model, mesh, variables, objective, limits, providers, scenarios,
                         own, offsets, linear)
    expanded = ExpandedForm(model, mesh, variables, objective, limits, providers,
                            solver.residual, scenarios, own, offsets, linear)
    assert kernels.layout.size == expanded.layout.size == (
        len(variables) + scenarios * (z.size + 2 + len(own)) - len(own))
    assert [(g.name, g.start, g.stop, g.design_only, g.scenario) for g in kernels.groups] \
        == [(g.name, g.start, g.stop, g.design_only, g.scenario) for g in expanded.groups]
    np.testing.assert_array_equal(kernels.lbg, expanded.lbg)
    np.testing.assert_array_equal(kernels.ubg, expanded.ubg)
    reference = reference_derivatives(expanded)
    rng = np.random.default_rng(29 + scenarios)
    # scenario k: the base device with its masses and stiffnesses spread by a few per cent
    bases = [bound.p * (1 + 0.03 * k * rng.uniform(-1, 1, size=bound.p.size))
             for k in range(scenarios)]
    deltas = [0.02 * bound.p * rng.uniform(-1, 1, size=bound.p.size) if offsets
              else np.zeros(0) for _ in range(scenarios)]
    c = rng.normal(size=kernels.layout.n_shared) if linear else np.zeros(0)
    P = np.concatenate([*(np.r_[b, drive.frequency, drive.dc, drive.ac, delta]
                          for b, delta in zip(bases, deltas, strict=True)), c, [1.7]])
    assert P.size == kernels.layout.parameter_size
    checked = 0
    for x in random_points(kernels, [v.nlp_bounds for v in variables], z, rng, 6):
        lam = rng.normal(size=kernels.lbg.size)
        expected = [np.asarray(ca.DM(v).full()) for v in reference(x, P, 0.8, lam)]
        if not all(np.all(np.isfinite(v)) for v in expected):
            continue   # a design where the model is not defined (e.g. does not assemble)
        got = kernel_derivatives(kernels, x, P, 0.8, lam)
        for name, a, b in zip(("g", "jacobian", "f", "gradient", "hessian"), got, expected,
                              strict=True):
            assert a.shape == b.shape, name
            assert relative_error(a, b) <= TOLERANCE, name
        checked += 1
        if offsets:     # the offsets enter: g moves when they are zeroed
            P0 = np.concatenate([*(np.r_[b, drive.frequency, drive.dc, drive.ac,
                                         np.zeros_like(b)] for b in bases), [1.7]])
            g0 = np.asarray(ca.DM(kernels.jac_g(x, P0)[0]).full())
            assert relative_error(g0, got[0]) > 1e-6
    assert checked >= 3


def test_one_interval_mesh_where_the_next_start_is_the_own(hover_case):
    """With one interval the continuity rows wrap onto the interval's own start, so the
    local Hessian block lands on itself: the oscillator, every objective."""
    model, p = oscillator()
    mesh = CollocationMesh(1, 4)
    solver = PeriodicOrbitSolver(model, mesh)
    variables = [DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4, log=True),
                 DesignVariable("drive.frequency", 10.0, 60.0, 31.0, 30.0)]
    limits = Limits(min_mean_lift=1e-12, power_scale=1e-6)
    rng = np.random.default_rng(1)
    for objective in ("lift", "lift_per_power"):
        kernels = KernelForm(model, mesh, variables, objective, limits, ())
        reference = reference_derivatives(ExpandedForm(model, mesh, variables, objective,
                                                       limits, (), solver.residual))
        P = np.r_[p, 31.0, 0.0, 40.0, 1.3]
        x = np.r_[0.0, 1.0, 0.3 * rng.normal(size=solver.size), 0.2, -0.2]
        lam = rng.normal(size=kernels.lbg.size)
        expected = [np.asarray(ca.DM(v).full()) for v in reference(x, P, 1.0, lam)]
        for a, b in zip(kernel_derivatives(kernels, x, P, 1.0, lam), expected, strict=True):
            assert relative_error(a, b) <= TOLERANCE


@pytest.fixture(scope="module")
def lf1203_forms(lf1203):
    """The two forms of the LF1203 problem of test_optimize (pitch-hinge thickness and
    frequency for lift per weight, pitch within 60 deg, hinges within yield), 20 x 4."""
    from flapopt.models import build_model

    model = build_model(lf1203, "air", "linearised")
    p = model.parameter_vector(lf1203.parameters)
    variables = [DesignVariable("wing.pitch_hinge.thickness", 5e-6, 75e-6, 25.74e-6, 25e-6,
                                log=True),
                 DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    limits = Limits(yield_safety_factor=1.0, max_pitch=np.radians(60))
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    drive = Drive(37.0, 75.0, 75.0)
    z = solver.solve_from_rest(drive, p, model.reference_coordinates(p).full().ravel()).z
    return {form: DesignProblem(model, variables, "lift_per_weight", limits, solver=solver,
                                providers=lf1203.kind.constraints, derivatives=form,
                                ipopt={"ipopt.max_iter": 6})
            for form in ("kernels", "expanded")}, p, drive, z


def test_ipopt_takes_the_same_steps_with_either_form(lf1203_forms):
    """Six IPOPT iterations from the same start reach the same iterate: IPOPT reads the
    kernels' derivatives as it reads CasADi's (a sparse gradient, for one, it would
    misread)."""
    problems, p, drive, z = lf1203_forms
    x0 = problems["kernels"].initial_x({"wing.pitch_hinge.thickness": 25.74e-6,
                                         "drive.frequency": 37.0}, z)
    iterates = {form: problem.solve(x0, p, drive).x for form, problem in problems.items()}
    assert np.max(np.abs(iterates["kernels"] - iterates["expanded"])) < 1e-8


def test_optimum_sensitivities_are_the_same_with_either_form(lf1203_forms):
    """The envelope-theorem gradient and the parametric sensitivities of the optimum
    (KKT system, parameter contraction) from the kernels' graph equal the expanded
    NLP's."""
    problems, p, drive, z = lf1203_forms
    x0 = problems["kernels"].initial_x({"wing.pitch_hinge.thickness": 25.74e-6,
                                         "drive.frequency": 37.0}, z)
    solution = problems["expanded"].solve(x0, p, drive)
    seeds = np.eye(solution.x.size)[:2]
    gradients, sensitivities = {}, {}
    for form, problem in problems.items():
        gradients[form] = problem.objective_parameter_gradient(solution)
        sensitivities[form] = problem.parametric_sensitivities(solution, seeds)
    assert relative_error(gradients["kernels"], gradients["expanded"]) <= TOLERANCE
    assert relative_error(sensitivities["kernels"], sensitivities["expanded"]) <= 1e-8


@dataclasses.dataclass(frozen=True)
class RowsOf:
    """A test provider: rows made by a function of the view, always applied."""

    make: object
    limit: str = ""

    def groups(self, view, limits):
        return [self.make(view)]


@pytest.mark.parametrize("rows, message", [
    (lambda v: Rows("coupled", "point", v.q[0, :].T - v.q[0, 0], -1.0, 1.0),
     "depends on the state at other mesh points"),
    (lambda v: Rows("difference", "point", ca.diff(v.q[0, :].T), -1.0, 1.0),
     "one value per mesh point"),
    (lambda v: Rows("state", "design", ca.sum1(v.q[0, :].T), -1.0, 1.0),
     "a design row depends on the orbit's state"),
])
def test_a_row_that_couples_mesh_points_is_refused(rows, message):
    model, _ = oscillator()
    solver = PeriodicOrbitSolver(model, CollocationMesh(4, 3))
    variable = DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4)
    for form in ("kernels", "expanded"):
        with pytest.raises(ConstraintError, match=message):
            DesignProblem(model, [variable], "lift", Limits(), solver=solver,
                          providers=(RowsOf(rows),), derivatives=form)


def test_a_design_row_may_use_means_over_the_orbit():
    """A design row of the mean input power (quadrature of the intervals' contributions)
    is accepted and equals the expanded NLP's."""
    model, p = oscillator()
    solver = PeriodicOrbitSolver(model, CollocationMesh(6, 3))
    variable = DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4)
    provider = RowsOf(lambda v: Rows("power", "design", v.mean("input_power", "test") / 1e-6,
                                     -np.inf, 1.0))
    problems = [DesignProblem(model, [variable], "lift", Limits(), solver=solver,
                              providers=(provider,), derivatives=form)
                for form in ("kernels", "expanded")]
    orbit = solver.solve(Drive(31.0, 0.0, 40.0), p, np.zeros(solver.size))
    x = problems[0].initial_x({"k": 5e-5}, orbit.z)
    P = problems[0].parameters(p, Drive(31.0, 0.0, 40.0))
    rows = [np.asarray(problem.evaluate(x, P)[6]).ravel()[problem.group("power").start]
            for problem in problems]
    assert rows[0] == pytest.approx(rows[1], rel=1e-14)
    assert not problems[0].group("power").design_only     # it depends on the orbit
    assert abs(rows[0]) > 1e-3



def test_the_kernels_do_not_depend_on_the_number_of_intervals(hover_case):
    """The interval's width and times are inputs: meshes of one degree share every
    kernel graph (so one compile serves them all), another degree does not."""
    bound, variables, limits, _, _, _, providers = hover_case

    def graphs(mesh):
        form = KernelForm(bound.model, mesh, variables, "lift_per_weight", limits, providers)
        return {name: k.function.serialize() for name, k in form.kernels.items()}

    assert graphs(CollocationMesh(5, 3)) == graphs(CollocationMesh(12, 3))
    assert graphs(CollocationMesh(5, 3))["interval_hessian"] != graphs(
        CollocationMesh(5, 4))["interval_hessian"]
