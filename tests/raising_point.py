"""A point analysis that raises at one coordinate, to test that an error of one point
fails that point only (importable by Dask worker processes, which inherit sys.path)."""

from __future__ import annotations

from flapopt.optimize.sweep import PointOutcome


class RaisingAnalysis:
    def outputs(self) -> dict[str, str]:
        return {"square": "1"}

    def sensitivity_paths(self, device) -> list[str]:
        return []

    def evaluate(self, device, drive, warm, wanted) -> PointOutcome:
        x = drive["drive.ac"]
        if x == 3.0:
            raise RuntimeError("this point always fails")
        return PointOutcome(True, "fine", {"square": x * x}, warm=x)


def context(study) -> tuple:
    return RaisingAnalysis(), lambda coords: (None, coords), []
