"""What both derivative forms of the design NLP share (`optimize.kernels`, the form IPOPT
is given; `optimize.expanded`, the whole NLP expanded to one SX graph, kept as the test
reference): the layout of the decision and parameter vectors for K scenarios, the design
put in place, the objective, the drive and performance rows every device has, and the
numbering of the constraint groups.

Decision vector x = [u, w_1, e_1, r_1, ..., w_K, e_K, r_K]: the scaled design variables u, shared
by the K scenarios (devices built to one design), and per scenario the orbit's scaled
collocation unknowns w_k and its flap bounds e_k = [phi_hi, phi_lo], and its recourse
variables r_k, if any (its own copies of named design variables: a built device's tuned
drive, `Layout`). Parameters
P = [p_base_1, drive_1, (delta_1,) ..., p_base_K, drive_K, (delta_K,) objective scale],
delta_k (n_p, SI, with `offsets` only) scenario k's additive offsets of the designed
parameters: its device takes value + delta_k[path] at each path a design variable sets
(a fabrication error about the designed value; the entries at other paths unused, the
base p_base_k carries those), and, with `linear_objective` only, c (one per shared
design variable) before the scale: IPOPT's f gains c^T u / scale (a linear term in the
scaled design variables, e.g. a first-order surrogate of a spread, `optimize.backoff`),
the objective reported (`evaluate`) not. Rows: scenario by
scenario, each in the order of its groups. The objective (maximised) is the mean of the
scenarios' objectives; IPOPT minimises f = -sum / scale (K times -mean / scale), the
scale the mean's magnitude at the start: each scenario then weighs against its own
rows' log-barrier terms as one device's objective does in its design NLP. (With
-mean / scale the K-fold barrier outweighed the objective: the hover study's 4 scenarios
in the since removed reduced space followed IPOPT's central path at mu 2e-3 to designs
without flapping, L/W 6e-10, where every derivative vanishes and IPOPT stopped with
Solve_Succeeded.) With K = 1 this is the design NLP of one device.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np

from flapopt.models import Model
from flapopt.optimize.constraints import Limits, Rows, Symbolic
from flapopt.optimize.design import DRIVE_VARIABLES, DesignVariable
from flapopt.outputs import lift_to_weight

Objective = Literal["lift_per_weight", "lift", "lift_per_power"]
#: flap bounds e = [phi_hi, phi_lo] per scenario
EXTRAS = 2


@dataclass(frozen=True)
class Layout:
    """Sizes and positions of the decision vector, the NLP parameters and the rows.

    `recourse` lists the design variables (by index) that every scenario has its own copy
    of (a built device's own tuned drive): they sit at the end of each scenario's block
    (in the variables' order),
    x = [u_shared, w_1, e_1, r_1, ..., w_K, e_K, r_K], and scenario k's design vector u_k
    (every variable, in order) takes the shared entries and its own r_k (`design`)."""

    n_design: int           # design variables, shared and recourse
    n_orbit: int
    n_parameters: int       # of the model
    scenarios: int = 1
    recourse: tuple[int, ...] = ()
    #: each scenario's parameters carry delta_k, the offsets of its designed parameters
    offsets: bool = False
    #: P carries c, the gradient of a linear term c^T u / scale added to IPOPT's f
    linear_objective: bool = False

    @property
    def n_shared(self) -> int:
        return self.n_design - len(self.recourse)

    @property
    def scenario_size(self) -> int:
        return self.n_orbit + EXTRAS + len(self.recourse)

    @property
    def size(self) -> int:
        return self.n_shared + self.scenarios * self.scenario_size

    def orbit(self, k: int) -> slice:
        start = self.n_shared + k * self.scenario_size
        return slice(start, start + self.n_orbit)

    def extras(self, k: int) -> slice:
        start = self.n_shared + k * self.scenario_size + self.n_orbit
        return slice(start, start + EXTRAS)

    def recourse_of(self, k: int) -> slice:
        """Scenario k's own copies of the recourse variables."""
        start = self.extras(k).stop
        return slice(start, start + len(self.recourse))

    def design(self, k: int) -> np.ndarray:
        """The positions in x of scenario k's design vector u_k."""
        own, shared = iter(range(self.recourse_of(k).start, self.recourse_of(k).stop)), \
            iter(range(self.n_shared))
        return np.array([next(own) if j in self.recourse else next(shared)
                         for j in range(self.n_design)], dtype=int)

    def bounds(self, variables: Sequence[DesignVariable]) -> tuple[np.ndarray, np.ndarray]:
        """lbx, ubx: every copy of a design variable within its bounds, the rest free."""
        lbx, ubx = np.full(self.size, -np.inf), np.full(self.size, np.inf)
        for k in range(self.scenarios):
            for v, i in zip(variables, self.design(k), strict=True):
                lbx[i], ubx[i] = v.nlp_bounds
        return lbx, ubx

    @property
    def scenario_parameters(self) -> int:
        """[p_base, drive] (and delta, with offsets) of one scenario."""
        return self.n_parameters * (2 if self.offsets else 1) + 3

    @property
    def parameter_size(self) -> int:
        return self.linear.stop + 1

    @property
    def linear(self) -> slice:
        """Where c sits in P (empty without `linear_objective`)."""
        start = self.scenarios * self.scenario_parameters
        return slice(start, start + (self.n_shared if self.linear_objective else 0))

    def parameters(self, k: int) -> slice:
        return slice(k * self.scenario_parameters, (k + 1) * self.scenario_parameters)

    @property
    def scale_index(self) -> int:
        return self.parameter_size - 1


@dataclass(frozen=True)
class ConstraintGroup:
    """Rows of g belonging to one named constraint (of one scenario), with their bounds."""

    name: str
    start: int
    stop: int
    lower: np.ndarray
    upper: np.ndarray
    #: the rows depend on the design alone, not on the orbit (e.g. assembly (4.1))
    design_only: bool = False
    scenario: int = 0

    @property
    def size(self) -> int:
        return self.stop - self.start


@dataclass(frozen=True)
class Block:
    """Consecutive rows of one scenario's g: the orbit equations, one provider's Rows or
    a generic row set, with their count and bounds; `start` once numbered."""

    name: str
    scope: Literal["orbit", "point", "design"]
    size: int
    lower: np.ndarray
    upper: np.ndarray
    orbit_free: bool
    start: int = 0


def blocks_of(rows: Sequence[Rows], points: int, orbit_rows: int,
              orbit_free: Callable[[Rows], bool]) -> list[Block]:
    """The orbit block and a block per Rows (a point Rows has a row at each of `points`
    mesh points), numbered in order."""
    blocks = [Block("orbit", "orbit", orbit_rows, np.zeros(orbit_rows), np.zeros(orbit_rows),
                    False)]
    start = orbit_rows
    for r in rows:
        size = points if r.scope == "point" else int(r.expression.shape[0])
        blocks.append(Block(r.name, r.scope, size,
                            np.broadcast_to(r.lower, size).astype(float),
                            np.broadcast_to(r.upper, size).astype(float),
                            r.scope == "design" and orbit_free(r), start))
        start += size
    return blocks


def groups_of(blocks: Sequence[Block], scenarios: int
              ) -> tuple[list[ConstraintGroup], np.ndarray, np.ndarray]:
    """The named groups of every scenario (consecutive blocks of one name are one group)
    and the bounds of g."""
    per_scenario = sum(b.size for b in blocks)
    groups: list[ConstraintGroup] = []
    for k in range(scenarios):
        merged: list[list[Block]] = []
        for b in blocks:
            if merged and merged[-1][0].name == b.name:
                merged[-1].append(b)
            else:
                merged.append([b])
        for parts in merged:
            start = k * per_scenario + parts[0].start
            groups.append(ConstraintGroup(
                parts[0].name, start, start + sum(b.size for b in parts),
                np.concatenate([b.lower for b in parts]),
                np.concatenate([b.upper for b in parts]),
                design_only=all(b.orbit_free for b in parts), scenario=k))
    lbg = np.concatenate([g.lower for g in groups])
    ubg = np.concatenate([g.upper for g in groups])
    return groups, lbg, ubg


def design_in_place(model: Model, variables: Sequence[DesignVariable], u: Symbolic,
                    base_p: Symbolic, base_drive: Symbolic, offset: Symbolic | None = None
                    ) -> tuple[Symbolic, Symbolic]:
    """The parameter vector p(u) and the drive [f, V_DC, V_AC](u): the base values with
    each design variable (and the parameters tied to it) put in place, plus, with
    `offset` (n_p), the offset of each path a variable sets (delta: p[path] = value +
    delta[path])."""
    names = model.parameter_names
    p = [base_p[i] for i in range(len(names))]
    drive = [base_drive[i] for i in range(3)]
    for k, v in enumerate(variables):
        value = v.from_nlp(u[k])
        if v.is_drive:
            drive[DRIVE_VARIABLES.index(v.name)] = value
        else:
            for path in v.paths:
                i = names.index(path)
                p[i] = value if offset is None else value + offset[i]
    return ca.vertcat(*p), ca.vertcat(*drive)


def drive_outputs_of(model: Model, drive: Symbolic, p: Symbolic) -> dict[str, Symbolic]:
    """The model's drive outputs by name (`Model.drive_outputs`) at the drive and design."""
    if model.drive_outputs is None:
        return {}
    y = model.drive_outputs(drive, p)
    return {name: y[i] for i, name in enumerate(model.drive_output_names)}


def source_power(mean_input_power: Symbolic, drive_outputs: dict[str, Symbolic]) -> Symbolic:
    """The source's mean power: the mechanical input power, plus the actuator's dielectric
    loss where its material has electrical data (an ideal drive returns the reactive
    energy)."""
    return mean_input_power + drive_outputs.get("electrical.dielectric_loss", 0)


def objective_value(name: Objective, mean_lift: Symbolic, weight: Symbolic,
                    mean_power: Symbolic) -> Symbolic:
    """What the design maximises: mean lift over weight, mean lift, or mean lift per mean
    input power."""
    return {"lift_per_weight": lift_to_weight(mean_lift, weight), "lift": mean_lift,
            "lift_per_power": mean_lift / mean_power}[name]


def rating(model: Model, limits: Limits, p: Symbolic, base_p: Symbolic
           ) -> Symbolic | float | None:
    """The actuator's voltage rating at the design p: fixed, or in proportion to the
    parameter `limits.rated_voltage_per` (a rated field E = V_rated / t_p)."""
    if limits.rated_voltage is None or limits.rated_voltage_per is None:
        return limits.rated_voltage
    i = model.parameter_names.index(limits.rated_voltage_per)
    return limits.rated_voltage * p[i] / base_p[i]


def drive_and_performance_rows(limits: Limits, drive: Symbolic,
                               voltage_rating: Symbolic | float | None,
                               mean_lift: Symbolic, weight: Symbolic,
                               mean_power: Symbolic) -> list[Rows]:
    """The voltage rating and the optional floors on lift, for every device; the mean
    input power row (scaled, unbounded unless a solve sets its epsilon: the Pareto
    front)."""
    dc, ac = drive[1], drive[2]
    rows: list[Rows] = []
    if voltage_rating is not None:
        rows.append(Rows("voltage", "design", ca.vertcat(dc + ac, ac - dc) / voltage_rating,
                         -np.inf, 1.0))
    if limits.min_mean_lift is not None:
        rows.append(Rows("min_lift", "design", mean_lift / limits.min_mean_lift, 1.0, np.inf))
    if limits.min_lift_to_weight is not None:
        rows.append(Rows("min_lift_to_weight", "design",
                         lift_to_weight(mean_lift, weight) / limits.min_lift_to_weight, 1.0,
                         np.inf))
    if limits.power_scale is not None:
        rows.append(Rows("max_mean_power", "design", mean_power / limits.power_scale,
                         -np.inf, np.inf))
    return rows


def lookup(names: Sequence[str], values: Symbolic) -> Callable[[str], Symbolic | None]:
    """A lookup of named entries of a vector (None for a name not among them)."""
    index = {name: i for i, name in enumerate(names)}
    return lambda name: values[index[name]] if name in index else None


def design_part(variables: Sequence[DesignVariable], values: dict[str, float]) -> np.ndarray:
    """u of design values (SI)."""
    return np.array([v.to_nlp(values[v.name]) for v in variables])


def design_values(variables: Sequence[DesignVariable], x: np.ndarray) -> dict[str, float]:
    """SI values of the design variables in a decision vector (or its first entries)."""
    return {v.name: float(v.from_nlp(float(x[k]))) for k, v in enumerate(variables)}


def orbit_part(model: Model, flap: int, z: np.ndarray) -> np.ndarray:
    """[w, phi_hi, phi_lo] of a scenario from its orbit's scaled unknowns: the flap bounds
    at the orbit's extremes."""
    phi = model.coordinate_scales[flap] * z.reshape(-1, 2 * model.n)[:, flap]
    return np.concatenate([z, [phi.max(), phi.min()]])


def scenario_parameters(p_base: np.ndarray, frequency: float, dc: float, ac: float,
                        offset: np.ndarray | None = None) -> np.ndarray:
    """[p_base, drive] of one scenario, and its designed parameters' offsets delta if
    given (`Layout.offsets`)."""
    return np.concatenate([p_base, [frequency, dc, ac],
                           *([] if offset is None else [offset])])
