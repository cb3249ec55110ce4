"""Command line: parses arguments and calls problems; no physics here.

Exit codes: 0 done (a sweep may record failed points), 1 the solver could not produce
the result (nothing replaced; diagnostics in `<destination>.failed/`), 2 invalid input or
destination (nothing computed, nothing written), 130 / 143 interrupted (SIGINT / SIGTERM;
nothing replaced)."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer

import flapopt
from flapopt import interrupts
from flapopt.config import load_device
from flapopt.device import Device, quantity_units
from flapopt.publish import Destination, OutputError, destination
from flapopt.results import SolverError, to_json, write_failure
from flapopt.schema import ConfigError
from flapopt.units import excerpt, ureg

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="flapopt: design of piezo-driven flapping-wing robots.")

#: most voltages of one `static --voltage` range
MAX_VOLTAGE_STEPS = 10_001


def _fail(message: str) -> None:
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


def _device(path: Path) -> Device:
    try:
        return Device.from_config(load_device(path))
    except ConfigError as err:
        _fail(str(err))


def _destination(path: Path) -> Destination:
    try:
        return destination(path)
    except OutputError as err:
        _fail(str(err))


def parse_range(text: str, field: str) -> np.ndarray:
    """'start:stop:step' (inclusive of stop) as an array; raises ConfigError naming field."""
    parts = text.split(":")
    try:
        start, stop, step = (float(v) for v in parts)
    except ValueError:
        raise ConfigError(f"{field}: expected START:STOP:STEP such as -150:150:5, "
                          f"got {excerpt(text)}") from None
    if not all(math.isfinite(v) for v in (start, stop, step)):
        raise ConfigError(f"{field}: expected finite numbers, got {excerpt(text)}")
    if step <= 0 or stop < start:
        raise ConfigError(f"{field}: expected STOP >= START and STEP > 0, got {excerpt(text)}")
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > MAX_VOLTAGE_STEPS:
        raise ConfigError(f"{field}: {count} values; at most {MAX_VOLTAGE_STEPS} (use a "
                          "larger STEP)")
    return start + step * np.arange(count)


def _display(value: float, si_unit: str, display_unit: str) -> str:
    if not si_unit or not display_unit:
        return f"{value:.6g}"
    converted = ureg.Quantity(value, si_unit).to(display_unit).magnitude
    return f"{converted:.6g} {display_unit}"


def _execute(target: Destination, resolved: dict[str, Any],
             work: Callable[[], dict]) -> dict:
    """Run `work` with signals recorded; map its failures to exit codes."""
    try:
        with interrupts.handling():
            summary = work()
            interrupts.check()
            return summary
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


@app.command()
def show(
    config: Annotated[Path, typer.Argument(help="device YAML file")],
    as_json: Annotated[bool, typer.Option("--json", help="one JSON object, SI values")] = False,
) -> None:
    """Print a device's resolved parameters and derived quantities."""
    device = _device(config)
    derived = device.derived()
    if as_json:
        typer.echo(to_json({**device.parameters, **derived}).rstrip())
        return
    units = quantity_units(device)
    typer.echo(f"{device.config.name}: {device.config.description}")
    for title, values in (("parameters", device.parameters), ("derived", derived)):
        typer.echo(f"\n{title}:")
        width = max(len(k) for k in values)
        for key, value in values.items():
            si, disp = units.get(key, ("", ""))
            typer.echo(f"  {key:<{width}}  {_display(value, si, disp)}")


@app.command()
def static(
    config: Annotated[Path, typer.Argument(help="device YAML file")],
    voltage: Annotated[str, typer.Option(help="DC voltages START:STOP:STEP in volts")] = (
        "-150:150:5"),
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
) -> None:
    """Nonlinear static equilibrium over a voltage range (eqs. 3.21 / 4.9)."""
    from flapopt.problems.settings import check_rated_voltage
    from flapopt.problems.static import run_static

    device = _device(config)
    try:
        voltages = parse_range(voltage, "--voltage")
        check_rated_voltage(float(np.max(np.abs(voltages))), device, "--voltage")
    except ConfigError as err:
        _fail(str(err))
    target = _destination(out or Path("results") / f"{device.config.name.lower()}_static")
    typer.echo(f"static equilibria of {device.config.name} at {len(voltages)} voltages "
               f"-> {target.path}")
    resolved = {"device": device.config.model_dump(), "voltage_V": voltages.tolist()}
    summary = _execute(target, resolved,
                       lambda: run_static(device, voltages, target, resolved))
    for key, value in summary.items():
        if isinstance(value, float):
            typer.echo(f"  {key}: {value:.4g}")


@app.command()
def run(
    study: Annotated[Path, typer.Argument(help="study YAML file")],
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
) -> None:
    """Run a study: writes summary.json, CSV, PNG and the resolved config."""
    from flapopt.problems import KINDS
    from flapopt.study import load_study

    try:
        loaded = load_study(study, KINDS)
    except ConfigError as err:
        _fail(str(err))
    target = _destination(out or Path("results") / loaded.name)
    subject = f" of {loaded.device.config.name}" if loaded.device is not None else ""
    typer.echo(f"{loaded.name}: {loaded.problem}{subject} -> {target.path}")
    kind = KINDS[loaded.problem]
    summary = _execute(target, loaded.resolved(), lambda: kind.run(loaded, target))
    for line in kind.headline(summary):
        typer.echo(f"  {line}")


def main() -> None:  # pragma: no cover - console entry
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
