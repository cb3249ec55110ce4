"""Aerodynamic models as parts with one interface: given the parameters, the derived
quantities and the coordinates and rates of the model they belong to, an aerodynamic
model returns its generalised forces (one per coordinate) and named outputs. A model in
air with `air_model: quasi_steady` adds them; a new aerodynamic model is one module with
a class of this shape."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import casadi as ca


@dataclass(frozen=True)
class AerodynamicLoads:
    """Generalised forces Q (a column, one entry per coordinate) and outputs by name."""

    generalized_forces: ca.SX
    outputs: dict[str, ca.SX]


class AerodynamicModel(Protocol):
    """An aerodynamic model of one model's coordinates."""

    label: str

    def loads(self, P: dict, D: dict, q: ca.SX, qd: ca.SX) -> AerodynamicLoads: ...
