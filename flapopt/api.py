"""The Python interface (`import flapopt as fo`): devices and studies loaded or built with
the same validation as the YAML files, run in the process, with typed results.

    import flapopt as fo

    device = fo.load_device("configs/devices/lf1203.yaml", {"wing.pitch_hinge.width": "2 mm"})
    orbit = fo.periodic(device, drives=[{"dc": "75 V", "ac": "50 V"}], frequency="36 Hz")
    orbit.get("mean_lift", units="uN")

Values are what a YAML file holds: unit strings ("36 Hz") or pint Quantities
(`fo.ureg("36 Hz")`, or a Quantity of any pint registry), numbers only where the quantity
has no dimension; SI inside. A study built here is the document a study file would hold,
validated by the same loader (`flapopt.study.study_of`), so its limits, process rules and
defaults are the CLI's. A run records SIGINT and SIGTERM as the CLI does (Ctrl-C or a
notebook's interrupt stops it, and nothing is written), and writes a result folder only
when given `out`."""

from __future__ import annotations

import copy
import dataclasses
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from flapopt.config import Inputs, with_overrides
from flapopt.device import Device, DeviceOrigin
from flapopt.documents import document_of
from flapopt.schema import ConfigError
from flapopt.study import RESOLVED_FILE, Execution, Study, load_resolved, study_of
from flapopt.study import load_study as load_study_file
from flapopt.typed_results import StudyResult, load_result, typed_result

# not `study` nor `optimize`: those are flapopt's modules flapopt.study and
# flapopt.optimize, which an import binds as attributes of the package, hiding a function
# of that name
__all__ = ["load_device", "load_study", "build_study", "run", "load_result", "periodic",
           "freqresp", "static", "optimize_design", "sweep", "sensitivity", "tolerance",
           "design_problem", "plain"]


def plain(value: Any) -> Any:
    """A value as a YAML document holds it: pint Quantities (of any registry) as exact
    texts with their unit, paths as strings, mappings and sequences likewise."""
    if hasattr(value, "magnitude") and hasattr(value, "units") and not isinstance(value, type):
        magnitude = value.magnitude
        try:
            number = float(magnitude)
        except (TypeError, ValueError):
            raise ConfigError(f"expected one number with a unit, got the Quantity {value!r}"
                              ) from None
        return f"{number!r} {value.units}"
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    return value


def _overrides(given: Mapping[str, Any] | None, keywords: Mapping[str, Any]) -> dict:
    """Dotted-path overrides from a mapping and keywords (`wing__span=...` is the path
    `wing.span`)."""
    out = {str(k): plain(v) for k, v in (given or {}).items()}
    out.update({k.replace("__", "."): plain(v) for k, v in keywords.items()})
    return out


def load_device(source: str | Path | Mapping[str, Any] | Device,
                overrides: Mapping[str, Any] | None = None, /, **keywords: Any) -> Device:
    """A device from its YAML file, a device document (the mapping a file holds) or
    another device, with values replaced by dotted path (`{"wing.span": "12 mm"}` or the
    keyword `wing__span="12 mm"`); ConfigError naming the field."""
    replaced = _overrides(overrides, keywords)
    if isinstance(source, Device):
        origin = _origin(source)
        path, document = origin.path, origin.document
        replaced = {**origin.overrides, **replaced}
    elif isinstance(source, Mapping):
        path, document = None, plain(dict(source))
    else:
        path = Path(source)
        if not path.is_file():
            raise ConfigError(f"{path}: " + ("is a folder, expected a YAML file"
                                             if path.is_dir() else "file not found"))
        path = path.resolve()
        document = Inputs().mapping(path)
    return Device.from_document(document, path, replaced)


def _origin(device: Device) -> DeviceOrigin:
    """Where a device came from; a device built otherwise (`Device.from_config`) is its
    own document."""
    if device.origin is not None:
        return device.origin
    return DeviceOrigin(None, document_of(device.config), {})


def load_study(source: str | Path | Mapping[str, Any],
               overrides: Mapping[str, Any] | None = None, /, *,
               relative_to: str | Path | None = None, **keywords: Any) -> Study:
    """A study: from its YAML file (with `overrides` of the document by dotted path, as
    `flapopt run --set`), from a study document (a mapping; relative paths in it are
    relative to `relative_to`, default the working folder), or from a result folder or
    its config.resolved.json: the study that wrote it, to run again (`relative_to` is the
    folder of the study file that ran, where its device file is looked for; see
    `flapopt.study.load_resolved`)."""
    from flapopt.problems import KINDS

    sets = _overrides(overrides, keywords)
    if isinstance(source, Mapping):
        document = with_overrides(plain(dict(source)), sets)
        name = str(document.get("name", "study"))
        folder = Path(relative_to) if relative_to is not None else Path.cwd()
        return study_of(document, folder / f"<{name}>", KINDS, Inputs())
    path = Path(source)
    if path.is_dir() or path.name == RESOLVED_FILE:
        if sets:
            raise ConfigError(f"{path}: overrides: a result's study runs as recorded; load "
                              "its study file to change it")
        return load_resolved(path, KINDS, relative_to)
    return load_study_file(path, KINDS, list(sets.items()))


def build_study(problem: str, settings: Mapping[str, Any] | None = None, *,
                device: str | Path | Mapping[str, Any] | Device | None = None,
                name: str | None = None, description: str = "",
                device_overrides: Mapping[str, Any] | None = None) -> Study:
    """A study built in Python: the document a study file would hold, validated the same
    way (`settings` as in the YAML, unit strings or pint Quantities). `device` is a
    device file, a device document or a loaded device (its file and overrides are kept,
    so the study records the file it came from)."""
    from flapopt.problems import KINDS

    inputs = Inputs()
    name = name or problem
    document: dict[str, Any] = {"name": name, "problem": problem,
                                "settings": plain(dict(settings or {})),
                                "description": description}
    overrides = plain(dict(device_overrides or {}))
    if isinstance(device, Mapping):
        device = load_device(device)
    if isinstance(device, Device):
        origin = _origin(device)
        overrides = {**origin.overrides, **overrides}
        if origin.path is not None:
            device = origin.path
        else:
            stand_in = Path.cwd() / f"<{name} device>"
            inputs.provide(stand_in, copy.deepcopy(origin.document))
            device = stand_in
    if device is not None:
        document["device"] = os.path.relpath(Path(device).resolve(), Path.cwd())
        document["device_overrides"] = overrides
    return study_of(document, Path(f"<{name}>"), KINDS, inputs)


def run(target: Study | str | Path, *, out: str | Path | None = None,
        workers: int | None = None, resume: bool = False,
        retry_failed: bool = False) -> StudyResult:
    """Run a study (or the study file at a path) in this process and return its typed
    result; with `out`, also publish its result folder there, as `flapopt run --out`
    does (`workers`, `resume`, `retry_failed` as its options; a checkpoint is kept only
    with `out`). SIGINT and SIGTERM stop it (`flapopt.interrupts.Interrupted`, a
    KeyboardInterrupt; nothing is written); a solver that cannot produce the result
    raises SolverError with its status (with `out`, its diagnostics are published into
    `<out>.failed/`)."""
    from flapopt import checkpoints, compiled, interrupts
    from flapopt.limits import check_workers
    from flapopt.problems import KINDS, run_kind
    from flapopt.publish import destination
    from flapopt.results import SolverError, write_failure, write_result

    the_study = target if isinstance(target, Study) else load_study(target)
    compiled.mode()
    if workers is not None:
        check_workers(workers)
    folder = destination(Path(out), "out") if out is not None else None
    if (resume or retry_failed) and folder is None:
        raise ConfigError("resume: continues the checkpoint of a result folder; give out=")
    the_study = dataclasses.replace(the_study, execution=Execution(
        workers, resume or retry_failed, retry_failed,
        None if folder is None else folder.checkpoint))
    kind = KINDS[the_study.problem]
    resolved = the_study.resolved()
    with checkpoints.claims(), interrupts.handling():
        try:
            result = run_kind(kind, the_study)
            interrupts.check()
            # rows taken once: the folder and the typed result both read them
            result.tables = {name: (header, [list(row) for row in rows])
                             for name, (header, rows) in result.tables.items()}
            if folder is not None:
                write_result(folder, resolved, result)
                checkpoints.remove_checkpoint(folder.checkpoint)
        except SolverError as err:
            if folder is not None:     # the diagnostics, as `flapopt run` publishes them
                write_failure(folder, resolved, err)
            raise
    if result.failure is not None:
        raise SolverError(result.failure)
    return typed_result(the_study.problem, result, resolved,
                        None if folder is None else folder.path)


def _kind_run(problem: str, device: Any, settings: dict[str, Any], name: str | None,
              out: str | Path | None) -> StudyResult:
    return run(build_study(problem, settings, device=device, name=name), out=out)


def periodic(device: str | Path | Mapping[str, Any] | Device, *,
             drive: Mapping[str, Any] | None = None, name: str | None = None,
             out: str | Path | None = None, **settings: Any) -> StudyResult:
    """The periodic steady states of a device (problem kind `periodic`; its settings as
    keywords, e.g. `frequency="36 Hz"` or `frequency={"start": ..., "stop": ...}`);
    `drive={"dc": ..., "ac": ...}` is `drives=[drive]`."""
    if drive is not None:
        settings["drives"] = [drive]
    return _kind_run("periodic", device, settings, name, out)


def freqresp(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
             out: str | Path | None = None, **settings: Any) -> StudyResult:
    """Modes and frequency response (problem kind `freqresp`, its settings as keywords)."""
    return _kind_run("freqresp", device, settings, name, out)


def static(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
           out: str | Path | None = None, **settings: Any) -> StudyResult:
    """The static equilibrium over DC voltages (problem kind `static`, e.g.
    `voltage={"start": "-150 V", "stop": "150 V", "step": "5 V"}`)."""
    return _kind_run("static", device, settings, name, out)


def optimize_design(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
             out: str | Path | None = None, **settings: Any) -> StudyResult:
    """A design optimisation (problem kind `optimize`: `design=[...]`, `objective=...`,
    `limits={...}`, ... as keywords): the same NLP, limits and process rules as a study
    file's."""
    return _kind_run("optimize", device, settings, name, out)


def sweep(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
          out: str | Path | None = None, **settings: Any) -> StudyResult:
    """A sweep of an inner analysis over a grid (problem kind `sweep`)."""
    return _kind_run("sweep", device, settings, name, out)


def sensitivity(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
                out: str | Path | None = None, **settings: Any) -> StudyResult:
    """Exact sensitivities of an inner analysis at one point (problem kind
    `sensitivity`)."""
    return _kind_run("sensitivity", device, settings, name, out)


def tolerance(device: str | Path | Mapping[str, Any] | Device, *, name: str | None = None,
              out: str | Path | None = None, **settings: Any) -> StudyResult:
    """A tolerance study: Monte-Carlo or Sobol over fabrication tolerances (problem kind
    `tolerance`)."""
    return _kind_run("tolerance", device, settings, name, out)


def design_problem(target: Study):
    """The design NLP of an optimize study, built as its run builds it (design variables
    with their process limits, every limit row, IPOPT), not solved: an `Optimization`
    (`variables`, `problem` — the `DesignProblem` —, `optimizer`, `limits`)."""
    from flapopt.problems.optimize import build_optimization

    if target.problem != "optimize":
        raise ConfigError(f"{target.path}: problem: a design problem is of an optimize "
                          f"study, not {target.problem!r}")
    return build_optimization(target)


