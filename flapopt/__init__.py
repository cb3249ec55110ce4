"""flapopt: design optimisation of insect-scale, piezo-driven flapping-wing robots.

The physics follows Mateti (2012), *Flapping wing mechanisms for pico air vehicles*
(PSNAV and LionFly); equation and table numbers in docstrings refer to it.
"""

__version__ = "0.1.0"
