"""Command line: parses arguments and calls problems; no physics here."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from flapopt.config import ConfigError, load_device
from flapopt.device import Device, quantity_units
from flapopt.results import SolverError
from flapopt.units import ureg

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="flapopt: design of piezo-driven flapping-wing robots.")


def _fail(message: str) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=2)


def _device(path: Path) -> Device:
    try:
        return Device.from_config(load_device(path))
    except ConfigError as err:
        _fail(str(err))


def parse_range(text: str, field: str) -> np.ndarray:
    """'start:stop:step' (inclusive of stop) as an array; raises ConfigError naming field."""
    parts = text.split(":")
    try:
        start, stop, step = (float(v) for v in parts)
    except ValueError:
        raise ConfigError(f"{field}: expected START:STOP:STEP such as -150:150:5, "
                          f"got {text!r}") from None
    if step <= 0 or stop < start:
        raise ConfigError(f"{field}: expected STOP >= START and STEP > 0, got {text!r}")
    count = int(np.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(count)


def _display(value: float, si_unit: str, display_unit: str) -> str:
    if not si_unit or not display_unit:
        return f"{value:.6g}"
    converted = ureg.Quantity(value, si_unit).to(display_unit).magnitude
    return f"{converted:.6g} {display_unit}"


@app.command()
def show(
    config: Annotated[Path, typer.Argument(help="device YAML file")],
    as_json: Annotated[bool, typer.Option("--json", help="one JSON object, SI values")] = False,
) -> None:
    """Print a device's resolved parameters and derived quantities."""
    device = _device(config)
    derived = device.derived()
    if as_json:
        typer.echo(json.dumps({**device.parameters, **derived}, indent=2))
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
    from problems.static import run_static

    device = _device(config)
    try:
        voltages = parse_range(voltage, "--voltage")
    except ConfigError as err:
        _fail(str(err))
    destination = out or Path("results") / f"{device.config.name.lower()}_static"
    typer.echo(f"static equilibria of {device.config.name} at {len(voltages)} voltages "
               f"-> {destination}")
    resolved = {"device": device.config.model_dump(), "voltage_V": voltages.tolist()}
    summary = run_static(device, voltages, destination, resolved)
    for key, value in summary.items():
        if isinstance(value, float):
            typer.echo(f"  {key}: {value:.4g}")


@app.command()
def run(
    study: Annotated[Path, typer.Argument(help="study YAML file")],
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
) -> None:
    """Run a study: writes summary.json, CSV, PNG and the resolved config."""
    from flapopt.study import load_study
    from problems import KINDS

    try:
        loaded = load_study(study, KINDS)
    except ConfigError as err:
        _fail(str(err))
    destination = out or Path("results") / loaded.name
    subject = f" of {loaded.device.config.name}" if loaded.device is not None else ""
    typer.echo(f"{loaded.name}: {loaded.problem}{subject} -> {destination}")
    kind = KINDS[loaded.problem]
    try:
        summary = kind.run(loaded, destination)
    except SolverError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(1) from None
    for line in kind.headline(summary):
        typer.echo(f"  {line}")


def main() -> None:  # pragma: no cover - console entry
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
