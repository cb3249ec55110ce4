"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and is a
`ProblemKind`: a `Settings` schema, `check(study)` for the checks that need the device
(run before anything is computed), `solve(study)` (every solver call of the kind, giving
its frozen `<Kind>Solution`), `report(study, solution) -> Result` (the summary, tables and
figures from the solution alone, written by `flapopt.results.write_result` and nothing
else; `registry.run_kind` composes the two) and `headline(summary)`, the lines for the
terminal. A kind that needs no device file sets
`NEEDS_DEVICE = False`. The kinds, and the point analyses of those that can be one point
of a sweep, are registered in `registry`."""

from __future__ import annotations

if __name__ != "flapopt.problems":  # pragma: no cover - a guard against a second copy
    raise ImportError("the problem kinds are the package flapopt.problems; import them under "
                      "that name, not as 'problems'")

from flapopt.problems.registry import KINDS, ProblemKind, run_kind  # noqa: E402

__all__ = ["KINDS", "ProblemKind", "run_kind"]
