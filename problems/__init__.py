"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and is a
`ProblemKind`: a `Settings` schema, `check(study)` for the checks that need the device
(run before anything is computed), `run(study) -> Result` (the summary, tables and
figures, written by `flapopt.results.write_result` and nothing else) and
`headline(summary)`, the lines for the terminal. A kind that needs no device file sets
`NEEDS_DEVICE = False`. The kinds, and the point analyses of those that can be one point
of a sweep, are registered in `registry`."""

from __future__ import annotations

if __name__ != "flapopt.problems":  # pragma: no cover - a guard against a second copy
    raise ImportError("the problem kinds are the package flapopt.problems; import them under "
                      "that name, not as 'problems'")

from flapopt.problems.registry import KINDS, ProblemKind  # noqa: E402

__all__ = ["KINDS", "ProblemKind"]
