"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and has a
`Settings` schema, a `run(study, destination) -> summary` function, a `headline(summary)`
giving the terminal lines, and optionally `check(study)` for checks that need
the device. A kind that needs no device file sets `NEEDS_DEVICE = False`."""

from __future__ import annotations

if __name__ != "flapopt.problems":  # pragma: no cover - a guard against a second copy
    raise ImportError("the problem kinds are the package flapopt.problems; import them under "
                      "that name, not as 'problems'")

from flapopt.problems import freqresp, optimize, periodic, simulate, tbeam_energy  # noqa: E402

KINDS = {"freqresp": freqresp, "periodic": periodic, "simulate": simulate,
         "optimize": optimize, "tbeam_energy": tbeam_energy}
