"""Physics of the parts of a device: plain functions of named parameters.

Every function accepts Python floats, NumPy arrays and CasADi SX/MX symbols and returns
the same kind, so the same code serves evaluation, derivatives and optimisation.
All quantities are SI, angles in radians.
"""
