"""flapopt: design optimisation of insect-scale, piezo-driven flapping-wing robots.

The physics follows Mateti (2012), *Flapping wing mechanisms for pico air vehicles*
(PSNAV and LionFly); equation and table numbers in docstrings refer to it.

The Python interface (`flapopt.api`, docs/api.md) is reached from here, imported when
first used so that `import flapopt` (and the command line) starts at once:

    import flapopt as fo
    result = fo.run(fo.load_study("configs/studies/lf1203_periodic.yaml"))
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: the public names and the module each comes from
_PUBLIC = {
    **{name: "flapopt.api" for name in (
        "load_device", "load_study", "build_study", "run", "periodic", "freqresp", "static",
        "optimize_design", "sweep", "sensitivity", "tolerance", "design_problem")},
    **{name: "flapopt.typed_results" for name in (
        "load_result", "StudyResult", "OrbitResult", "LinearResult", "DesignResult",
        "SweepResult", "ToleranceResult", "CalibrationResult")},
    "Device": "flapopt.device", "Study": "flapopt.study", "ConfigError": "flapopt.schema",
    "SolverError": "flapopt.results", "Interrupted": "flapopt.interrupts",
    "ureg": "flapopt.units",
}
__all__ = [
    "CalibrationResult", "ConfigError", "DesignResult", "Device", "Interrupted",
    "LinearResult", "OrbitResult", "SolverError", "Study", "StudyResult", "SweepResult",
    "ToleranceResult", "__version__", "build_study", "design_problem", "freqresp",
    "load_device", "load_result", "load_study", "optimize_design", "periodic", "run",
    "sensitivity", "static", "sweep", "tolerance", "ureg"]

if TYPE_CHECKING:
    from flapopt.api import (
        build_study,
        design_problem,
        freqresp,
        load_device,
        load_study,
        optimize_design,
        periodic,
        run,
        sensitivity,
        static,
        sweep,
        tolerance,
    )
    from flapopt.device import Device
    from flapopt.interrupts import Interrupted
    from flapopt.results import SolverError
    from flapopt.schema import ConfigError
    from flapopt.study import Study
    from flapopt.typed_results import (
        CalibrationResult,
        DesignResult,
        LinearResult,
        OrbitResult,
        StudyResult,
        SweepResult,
        ToleranceResult,
        load_result,
    )
    from flapopt.units import ureg


def __getattr__(name: str) -> Any:
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'flapopt' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))
