"""Problem kinds: the glue from a validated config to an analysis and a result.

Each module handles one kind that a study YAML can name (`problem: freqresp`)."""
