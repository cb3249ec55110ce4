"""IPOPT on a form of the design NLP (`optimize.kernels` or `optimize.expanded`): its
options, one nlpsol per iteration budget, the compiled kernels once they are ready, and
the wall-clock safety net — what a design problem of one device and one of several
scenarios share."""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapopt import interrupts
from flapopt.blas_threads import pin_solver_threads
from flapopt.compiled import Compiler
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.expanded import ExpandedForm
from flapopt.optimize.kernels import KernelForm, KernelGraph
from flapopt.optimize.solve_limits import SolveDeadline, SolveLimits, stopped_by

#: IPOPT's iteration limit of every solve (a multi-start start may have a smaller budget)
MAX_ITERATIONS = 500
# bound multipliers start at mu / slack rather than at 1 (IPOPT's default): from the same
# 9 starts, 42 % fewer iterations on the redesign study (6 of them reaching its best
# optimum instead of 2) and 12 % fewer on the hover study (benchmarks/ipopt_options.py)
# A step that needs the Hessian perturbed by more than 1e7 (IPOPT's default allows 1e20)
# fails: IPOPT tries its restoration phase instead, or ends the solve. Such steps are what
# made some hover starts take seconds per iteration: at lg(rg) 7-10 each trial
# factorisation of MUMPS carries ever more delayed pivots (hover's start 21: 0.48 M reals
# of factor unperturbed, 3.6 M at 1.3e8, after a reallocation), 5-34 s an iteration, so
# that starts 14, 16, 21, 22 of hover.yaml (and 19 on a loaded machine) ended at the 120 s
# wall-clock safety net, which of them depending on the load. Measured on all 24 starts
# (2026-12-21, against the previous cap 1e10): the 11 converging starts whose
# perturbations stay below 1e7 (at most 8.3e6) take bitwise the same iterations; 19 takes
# 378 instead of 355 to the same optimum; 14 and 21 converge to it too, 22 to the zero-lift
# stationary point, 16 stops at its 500-iteration budget (43 s of CPU, the slowest; the
# safety net reached by none on a machine loaded twice over). A cap of 1e8 leaves 16 at
# the safety net; 1e6 loses start 12. max_lift_per_weight's 8 starts and robobee_optimize's
# 4 take bitwise their committed iterations.
OPTIONS = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
           "ipopt.tol": 1e-8, "ipopt.max_iter": MAX_ITERATIONS,
           "ipopt.mu_strategy": "adaptive", "ipopt.bound_mult_init_method": "mu-based",
           "ipopt.max_hessian_perturbation": 1e7,
           "ipopt.linear_solver": "mumps", "show_eval_warnings": False}


@dataclass(frozen=True)
class Run:
    """One IPOPT solve: its outputs, statistics (the status replaced by the limit that
    stopped it), which limit that was, and its wall time."""

    result: dict[str, np.ndarray]
    stats: dict
    stopped_by: str | None
    wall_time_s: float
    inputs: dict[str, np.ndarray]


class Ipopt:
    """IPOPT on a form; with the kernel form, on its compiled kernels once all are ready
    (`flapopt.compiled`: FLAPOPT_COMPILE), which give bitwise the values of CasADi's
    virtual machine, faster."""

    def __init__(self, form: KernelForm | ExpandedForm, options: dict | None = None):
        pin_solver_threads()   # the same path on any machine, from the CLI or from Python
        self.form = form
        self._deadline = SolveDeadline(form.x.shape[0], form.lbg.size, form.P.shape[0])
        self._options = {**OPTIONS, **(options or {}), "iteration_callback": self._deadline}
        self._solvers: dict[int, ca.Function] = {}
        self.compiler = Compiler(
            {name: kernel.function for name, kernel in form.kernels.items()},
            identities=form.identities,
            plain=frozenset(name for name, kernel in form.kernels.items() if not kernel.hot)
        ) if isinstance(form, KernelForm) else None
        self._graph: KernelForm | ExpandedForm | KernelGraph = form
        self._use_compiled_kernels(wait=False)
        if self.compiler is None or not self.compiler.compiling:
            self._solver(None)   # built now: a problem's build time includes IPOPT's
        # else at the first solve, once the kernels compiling (`on`, a cold cache) are
        # done: the build goes on meanwhile, and that solve's time includes the wait

    @property
    def graph(self) -> KernelForm | ExpandedForm | KernelGraph:
        """What the nlpsols' derivatives come from: the form, or its compiled graph."""
        self._use_compiled_kernels()
        return self._graph

    @property
    def nlp(self) -> ca.Function:
        """IPOPT on the NLP with its full iteration limit (and its derivative Functions)."""
        self._use_compiled_kernels()
        return self._solver(None)

    def _use_compiled_kernels(self, wait: bool = True) -> None:
        """Take the compiled kernels once all are ready (at the start, once those
        compiling for this run are done — waiting for them unless not `wait` — or when
        the background compiler finishes): the nlpsols are built again on the compiled
        graph."""
        if self.compiler is None or self._graph is not self.form:
            return
        assert isinstance(self.form, KernelForm)   # only a kernel form has a compiler
        compiled = self.compiler.ready(wait)
        if compiled:
            self._graph = self.form.graph(compiled)
            self._solvers.clear()

    def _solver(self, iterations: int | None) -> ca.Function:
        """The nlpsol that stops after `iterations` IPOPT iterations (None: the NLP's
        limit), built on first use: IPOPT's options are fixed when it is built."""
        most = int(self._options["ipopt.max_iter"])
        iterations = most if iterations is None else min(iterations, most)
        if iterations not in self._solvers:
            # f and g from the form's graph, which nlpsol differentiates once for the
            # final multipliers (compiled kernels have no derivatives of their own)
            form = self.form
            self._solvers[iterations] = ca.nlpsol(
                "design", "ipopt", {"x": form.x, "p": form.P, "f": form.f, "g": form.g},
                # the graph is the form's own or, for a kernel form, its compiled one
                {**self._options, **form.nlpsol_options(self._graph),  # type: ignore[arg-type]
                 "ipopt.max_iter": iterations})
        return self._solvers[iterations]

    def run(self, x0: np.ndarray, parameters: np.ndarray, variables: list[DesignVariable],
            lbg: np.ndarray, ubg: np.ndarray, limits: SolveLimits | None = None) -> Run:
        """Solve from x0 with the design variables (every scenario's copy of a recourse
        variable) within their bounds, the rest of x free, stopped by `limits` if given."""
        lbx, ubx = self.form.layout.bounds(variables)
        inputs = {"x0": x0, "p": parameters, "lbx": lbx, "ubx": ubx, "lbg": lbg,
                  "ubg": ubg}
        limits = limits or SolveLimits()
        self._use_compiled_kernels()
        solver = self._solver(limits.iterations)
        start = time.perf_counter()
        self._deadline.start(limits.seconds)
        result = solver(**inputs)
        interrupts.check()   # IPOPT turns Ctrl-C into a status; stop the run instead
        wall = time.perf_counter() - start
        stats = dict(solver.stats())
        stop = stopped_by(stats, self._deadline)
        return Run({k: np.asarray(v).ravel() for k, v in result.items()}, stats, stop, wall,
                   inputs)
