"""The collocation mesh of a study's orbits (`mesh:` of the periodic, optimize and
calibrate kinds) and its check against the memory available."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from flapopt.analysis.collocation import CollocationMesh
from flapopt.limits import LimitError, check_memory
from flapopt.schema import ConfigError, StrictModel


class MeshSettings(StrictModel):
    intervals: Annotated[int, Field(ge=1, le=2000)] = 40
    """Collocation intervals over one period (a uniform mesh); more resolve the orbit finer at the
    cost of memory and time."""
    degree: Annotated[int, Field(ge=1, le=9)] = 4
    """Collocation points in each interval, the degree of each interval's polynomial."""
    scheme: Literal["legendre", "radau"] = "legendre"
    """The collocation points: `legendre` (Legendre-Gauss roots, of order 2d at the interval
    ends, d the degree) or `radau` (Gauss-Radau roots, of order 2d - 1)."""

    def mesh(self) -> CollocationMesh:
        return CollocationMesh(self.intervals, self.degree, self.scheme)


def check_mesh(mesh: MeshSettings, coordinates: int, field: str) -> None:
    """Refuse a mesh whose collocation equations for a model of that many coordinates
    would not fit in the memory available (estimated before building them)."""
    try:
        check_memory(mesh.mesh().estimated_memory(coordinates), field)
    except LimitError as err:
        raise ConfigError(str(err)) from None
