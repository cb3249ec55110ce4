"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and has a
`Settings` schema, a `run(study, destination) -> summary` function, a `headline(summary)`
giving the terminal lines, and optionally `check(study)` for checks that need
the device. A kind that needs no device file sets `NEEDS_DEVICE = False`."""

from __future__ import annotations

from problems import freqresp, optimize, periodic, simulate, tbeam_energy

KINDS = {"freqresp": freqresp, "periodic": periodic, "simulate": simulate,
         "optimize": optimize, "tbeam_energy": tbeam_energy}
