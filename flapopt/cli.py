"""Command line: parses arguments and calls problems; no physics here.

Exit codes: 0 done (a sweep may record failed points), 1 the solver could not produce
the result (nothing replaced; diagnostics in `<destination>.failed/`), 2 invalid input or
destination (nothing computed, nothing written), 130 / 143 interrupted (SIGINT / SIGTERM;
nothing replaced)."""

from __future__ import annotations

import os

# One BLAS thread unless the user says otherwise, set before any BLAS library loads
# (numpy's as well; CasADi's own is pinned wherever flapopt builds IPOPT,
# `flapopt.blas_threads`): flapopt's parallelism is across processes (Dask workers), and
# OpenBLAS's waiting threads compete with MUMPS for the cores (a 16-scenario design NLP
# factorises 1.8x faster on one thread on two cores; the single-device NLP takes the same
# time either way)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import re  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import TYPE_CHECKING, Annotated, NoReturn  # noqa: E402

import typer  # noqa: E402

import flapopt  # noqa: E402

# The physics, units and solvers are imported by the commands that need them, so that
# `flapopt --version` and `--help` start at once.
if TYPE_CHECKING:
    from flapopt.device import Device
    from flapopt.publish import Destination
    from flapopt.study import Study

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="flapopt: design of piezo-driven flapping-wing robots.")

def _fail(message: str) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=2)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"flapopt {flapopt.__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="print the version and exit")] = False,
) -> None:
    """flapopt: design of piezo-driven flapping-wing robots."""


def _device(path: Path, inputs=None) -> Device:
    from flapopt.config import load_device
    from flapopt.device import Device
    from flapopt.schema import ConfigError

    try:
        return Device.from_config(load_device(path, inputs))
    except ConfigError as err:
        _fail(str(err))


def _destination(path: Path, label: str) -> Destination:
    from flapopt.publish import OutputError, destination

    try:
        return destination(path, label)
    except OutputError as err:
        _fail(str(err))


SetOption = Annotated[list[str] | None, typer.Option(
    "--set", metavar="PATH=VALUE", help="replace a value of the study document by dotted "
    "path, the value read as YAML (e.g. settings.mesh.intervals=60); repeatable")]


def _study(path: Path, sets: list[str] | None) -> Study:
    """The study file with its `--set` overrides, validated; exit 2 naming the field."""
    from flapopt.overrides import parse_set
    from flapopt.problems import KINDS
    from flapopt.schema import ConfigError
    from flapopt.study import load_study

    try:
        return load_study(path, KINDS, [parse_set(text) for text in sets or ()])
    except ConfigError as err:
        _fail(str(err))


def voltage_range(text: str) -> dict[str, str]:
    """'START:STOP:STEP' in volts as the `voltage` settings of the static kind; ConfigError
    naming --voltage."""
    from flapopt.schema import ConfigError
    from flapopt.units import excerpt

    parts = text.split(":")
    if len(parts) != 3 or not all(part.strip() for part in parts):
        raise ConfigError(f"--voltage: expected START:STOP:STEP such as -150:150:5, "
                          f"got {excerpt(text)}")
    return dict(zip(("start", "stop", "step"), (f"{part.strip()} V" for part in parts),
                    strict=True))


def _execute(study: Study, out: Path | None, workers: int | None = None,
             resume: bool = False, retry_failed: bool = False) -> None:
    """Check the destination, run the study's problem kind with signals recorded, publish
    its result (and then drop its checkpoint), print its headline; map failures to exit
    codes."""
    import dataclasses

    from flapopt import checkpoints, compiled, interrupts
    from flapopt.problems import KINDS, run_kind
    from flapopt.publish import OutputError
    from flapopt.results import SolverError, write_failure, write_result
    from flapopt.schema import ConfigError
    from flapopt.study import Execution

    try:
        compiled.mode()   # FLAPOPT_COMPILE, refused before anything is computed
    except ValueError as err:
        _fail(str(err))

    kind = KINDS[study.problem]
    target = _destination(out, "--out") if out is not None else _destination(
        Path("results") / study.name, "output folder")
    subject = f" of {study.device.config.name}" if study.device is not None else ""
    typer.echo(f"{study.name}: {study.problem}{subject} -> {target.path}")
    if (resume or retry_failed) and not getattr(kind, "CHECKPOINTS", False):
        typer.echo(f"note: --resume: a {study.problem} study keeps no checkpoint (sweeps and "
                   "tolerance studies do); it runs whole", err=True)
    study = dataclasses.replace(study, execution=Execution(
        workers, resume or retry_failed, retry_failed, target.checkpoint))
    resolved = study.resolved()
    try:
        with checkpoints.claims(), interrupts.handling():
            result = run_kind(kind, study)
            interrupts.check()
            write_result(target, resolved, result)
            checkpoints.remove_checkpoint(target.checkpoint)
    except SolverError as err:
        failed = write_failure(target, resolved, err)
        message = str(err) if err.diagnostics is not None else f"{err}; diagnostics in {failed}"
        typer.echo(f"error: {message}", err=True)
        raise typer.Exit(1) from None
    except interrupts.Interrupted as err:
        typer.echo(f"interrupted ({err}): nothing was replaced in {target.path}", err=True)
        raise typer.Exit(err.exit_code) from None
    except KeyboardInterrupt:
        typer.echo(f"interrupted: nothing was replaced in {target.path}", err=True)
        raise typer.Exit(130) from None
    except (OutputError, ConfigError) as err:   # the destination changed; a model or
        _fail(str(err))                        # constraint the options cannot build
    for line in kind.headline(result.summary):
        typer.echo(f"  {line}")


@app.command()
def show(
    config: Annotated[Path, typer.Argument(help="device YAML file")],
    as_json: Annotated[bool, typer.Option("--json", help="one JSON object, SI values")] = False,
) -> None:
    """Print a device's resolved parameters and derived quantities."""
    from flapopt.results import to_json

    device = _device(config)
    derived = device.derived()
    if as_json:
        typer.echo(to_json({**device.parameters, **derived}).rstrip())
        return
    space = device.parameter_space
    typer.echo(f"{device.config.name}: {device.config.description}")
    typer.echo(f"model {device.kind.name}: {device.kind.description}")
    for title, values in (("parameters", device.parameters), ("derived", derived)):
        typer.echo(f"\n{title}:")
        width = max(len(k) for k in values)
        for key, value in values.items():
            shown, unit = space.display(key, value)
            typer.echo(f"  {key:<{width}}  {shown:.6g} {unit}".rstrip())


@app.command()
def static(
    config: Annotated[Path, typer.Argument(help="device YAML file")],
    voltage: Annotated[str, typer.Option(help="DC voltages START:STOP:STEP in volts")] = (
        "-150:150:5"),
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
) -> None:
    """Nonlinear static equilibrium over a voltage range (eqs. 3.21 / 4.9)."""
    from flapopt.config import Inputs, validate
    from flapopt.problems import static as static_kind
    from flapopt.schema import ConfigError
    from flapopt.study import device_study

    inputs = Inputs()
    device = _device(config, inputs)
    try:
        settings = validate(static_kind.Settings, {"voltage": voltage_range(voltage)},
                            "--voltage")
        study = device_study(config, device, "static", settings,
                             f"{device.config.name.lower()}_static", inputs)
        static_kind.check(study)
    except ConfigError as err:
        _fail(re.sub(r"^--voltage: voltage[.:] ?", "--voltage: ", str(err)).replace(
            f"{config}: settings.voltage", "--voltage"))
    _execute(study, out)


@app.command()
def run(
    study: Annotated[Path, typer.Argument(help="study YAML file")],
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
    workers: Annotated[int | None, typer.Option(
        help="points in parallel: 1 serial, N a local Dask cluster of up to N worker "
        "processes, at most 4 per CPU (overrides the study's executor)")] = None,
    resume: Annotated[bool, typer.Option(
        "--resume", help="continue an interrupted sweep or tolerance study from its "
        "checkpoint (same destination): only the missing points are computed")] = False,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="with --resume, compute the failed points again")] = False,
    sets: SetOption = None,
) -> None:
    """Run a study: writes summary.json, CSV, PNG and the resolved config."""
    from flapopt.limits import LimitError, check_workers

    try:
        if workers is not None:
            check_workers(workers)
    except LimitError as err:
        _fail(f"--workers: {err}")
    _execute(_study(study, sets), out, workers, resume, retry_failed)


@app.command()
def check(
    study: Annotated[Path, typer.Argument(help="study YAML file")],
    sets: SetOption = None,
) -> None:
    """Validate a study (and its --set overrides) without running it: prints "valid" and
    an estimate of the work, or the error (exit 2); writes nothing."""
    from unittest import mock

    from flapopt import compiled
    from flapopt.problems.estimates import estimate

    # a check solves nothing, so it leaves no kernel to be compiled after it exits
    with mock.patch.dict(os.environ, {compiled.MODE_ENV: "off"}):
        lines = estimate(_study(study, sets))
    typer.echo(f"valid: {lines[0]}")
    for line in lines[1:]:
        typer.echo(line)


@app.command()
def schema(
    kind: Annotated[str | None, typer.Argument(
        help="a problem kind (e.g. optimize), or device")] = None,
    device_kind: Annotated[str | None, typer.Option(
        "--kind", help="with device: the device kind (its `model:`)")] = None,
    markdown: Annotated[bool, typer.Option(
        "--markdown", help="instead: the settings reference of every problem and device "
        "kind (docs/settings.md)")] = False,
) -> None:
    """Print the JSON Schema of a problem kind's study settings, or of a device file; with
    --markdown, the settings reference of every kind."""
    import json

    from flapopt.json_schemas import DEVICE, device_schema, settings_schema
    from flapopt.problems import KINDS
    from flapopt.schema import ConfigError

    if markdown:
        if kind is not None or device_kind is not None:
            _fail("--markdown: the reference of every kind; give no KIND or --kind")
        from flapopt.settings_reference import markdown as reference

        typer.echo(reference(KINDS), nl=False)
        return
    try:
        if kind is None:
            raise ConfigError(f"KIND: required (a problem kind {sorted(KINDS)} or "
                              f"{DEVICE!r}), or --markdown")
        if device_kind is not None and kind != DEVICE:
            raise ConfigError(f"--kind: a device kind, given only with {DEVICE!r}")
        found = device_schema(device_kind) if kind == DEVICE else settings_schema(kind, KINDS)
    except ConfigError as err:
        _fail(str(err))
    typer.echo(json.dumps(found, indent=2))


def main() -> None:  # pragma: no cover - console entry
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
