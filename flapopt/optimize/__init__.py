"""Design optimisation with the periodic orbit inside the NLP.

- `design`: design variables (device parameters by config path, drive settings), bounds
  and the scaled/log transform to NLP variables.
- `processes`: fabrication processes and the thickness limits they impose.
- `nlp`: the simultaneous NLP (design + collocation orbit), constraints, objective, IPOPT.
- `optimizer`: a run — start from a continuation sweep, multi-start, verification.
"""
