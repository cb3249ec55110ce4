"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`) and has a
`Settings` schema and a `run(study, destination)` function."""

from __future__ import annotations

from problems import freqresp

KINDS = {"freqresp": freqresp}
