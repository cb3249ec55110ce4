"""A small design NLP solved from its start sweep, shared by the tests of the design
limits: the optimum, its optimizer, and the names of its active constraints."""

from __future__ import annotations

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive
from flapopt.device import Device
from flapopt.models import build_model
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer


def solve_design(device: Device, variables: list[DesignVariable], limits: Limits,
                 drive: Drive, start: tuple[float, float, int] | None,
                 kinematics: str = "linearised", mesh: CollocationMesh | None = None,
                 linear_objective: bool = False):
    """(optimizer, solution, active constraint names) of lift per weight from the sweep
    `start` = (lowest, highest frequency, points) at the variables' initial values (None:
    from the linear steady state at the drive); `mesh` and `linear_objective` as for
    DesignProblem."""
    model = build_model(device, "air", kinematics)
    problem = DesignProblem(model, variables, "lift_per_weight", limits, mesh=mesh,
                            providers=device.kind.constraints,
                            linear_objective=linear_objective)
    optimizer = DesignOptimizer(problem, model.parameter_vector(device.parameters), drive)
    solution = optimizer.solve(optimizer.start({v.name: v.initial for v in variables}, start))
    return optimizer, solution, {c["constraint"] for c in solution.active_constraints}
