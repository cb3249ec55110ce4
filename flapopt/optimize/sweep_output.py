"""What a sweep leaves: the point entries of its summary, a tidy table (one row per
point) and, for a grid, an xarray Dataset (NetCDF) whose dimensions are named by the
swept paths, with the units as attributes."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from flapopt.optimize.sweep import Plan, PointRecord
from flapopt.outputs import description, split_key


def point_entry(record: PointRecord, outputs: Sequence[str] | None = None) -> dict[str, Any]:
    """A point of summary.json: coordinates (SI), outputs (those named, or all),
    sensitivities, status."""
    outcome = record.outcome
    names = list(outcome.outputs) if outputs is None else list(outputs)
    return {"coords": record.coords, "ok": outcome.ok, "status": outcome.status,
            "outputs": {n: outcome.outputs[n] for n in names if n in outcome.outputs},
            "sensitivities": {n: outcome.sensitivities[n] for n in names
                              if n in outcome.sensitivities},
            "flags": outcome.flags, "start": record.start,
            "seconds": round(record.seconds, 4), **({"details": outcome.details}
                                                      if outcome.details else {})}


def sensitivity_column(output: str, path: str) -> str:
    return f"d({output})/d({path})"


def quantity_name(output: str, unit: str) -> str:
    """An output's name without the unit label its key carries when that is its unit
    (`phi_pp_deg` in deg -> `phi_pp`, `pitch_hinge_stiffness_uNm` in uN*m ->
    `pitch_hinge_stiffness`), for a heading `name [unit]`."""
    name, labelled = split_key(output)
    same = labelled is not None and labelled.display.replace(" ", "*") == unit.replace(" ", "*")
    return name if same else output


def variable_attributes(name: str, unit: str) -> dict[str, str]:
    """A NetCDF variable's attributes: its unit and `long_name` (the catalogue's
    description of the quantity, or its name)."""
    return {"units": unit, "long_name": description(name) or quantity_name(name, unit)}


def tidy_table(records: Sequence[PointRecord], paths: Sequence[str], outputs: dict[str, str],
               wanted: Sequence[str], units: dict[str, str]
               ) -> tuple[list[str], list[list[Any]]]:
    """CSV header (units in the names) and one row per point: coordinates, outputs,
    sensitivities (output unit per SI unit of the parameter), ok, status, flags."""
    def unit(path: str) -> str:
        return units.get(path) or "1"

    header = [f"{p} [{unit(p)}]" for p in paths]
    header += [f"{quantity_name(name, u)} [{u}]" for name, u in outputs.items()]
    header += [f"{sensitivity_column(quantity_name(o, u), p)} [{u}/{unit(p)}]"
               for o, u in outputs.items() for p in wanted if _has_sensitivity(records, o)]
    header += ["ok", "status", "flags"]
    rows = []
    for r in records:
        o = r.outcome
        row = [r.coords.get(p) for p in paths] + [o.outputs.get(name) for name in outputs]
        row += [o.sensitivities.get(out, {}).get(p) for out in outputs for p in wanted
                if _has_sensitivity(records, out)]
        rows.append(row + [o.ok, o.status, ";".join(o.flags)])
    return header, rows


def _has_sensitivity(records: Sequence[PointRecord], output: str) -> bool:
    return any(output in r.outcome.sensitivities for r in records)


def grid_dataset(plan: Plan, records: Sequence[PointRecord], outputs: dict[str, str],
                 wanted: Sequence[str], units: dict[str, str], attrs: dict[str, Any]):
    """The grid as an xarray Dataset: one variable per output and per sensitivity
    (NaN where a point failed or was not computed), `ok` (bool), `status` (text)."""
    import xarray as xr

    dims = [axis.path for axis in plan.axes]
    shape = tuple(len(axis.values) for axis in plan.axes)
    coords = {}
    for axis in plan.axes:
        values = list(axis.values) if axis.numeric else [str(v) for v in axis.values]
        coords[axis.path] = (axis.path, values, {"units": axis.unit or "1",
                                                 "long_name": axis.path})
    data: dict[str, tuple] = {}
    ok = np.zeros(shape, dtype=bool)
    status = np.full(shape, "not evaluated", dtype=object)
    for r in records:
        index = plan.grid_index[r.index]
        ok[index] = r.outcome.ok
        status[index] = r.outcome.status
    data["ok"] = (dims, ok, {"long_name": "point converged and verified"})
    data["status"] = (dims, status.astype(str), {"long_name": "solver status"})
    for name, unit in outputs.items():
        array = np.full(shape, np.nan)
        for r in records:
            value = r.outcome.outputs.get(name)
            if value is not None:
                array[plan.grid_index[r.index]] = value
        data[name] = (dims, array, variable_attributes(name, unit))
        for path in wanted:
            if not _has_sensitivity(records, name):
                continue
            grad = np.full(shape, np.nan)
            for r in records:
                value = r.outcome.sensitivities.get(name, {}).get(path)
                if value is not None:
                    grad[plan.grid_index[r.index]] = value
            data[f"d_{name}_d_{path}"] = (dims, grad, {
                "units": f"{unit}/{units.get(path) or '1'}",
                "long_name": f"exact derivative of {quantity_name(name, unit)} with respect to "
                             f"{path}"})
    return xr.Dataset(data, coords=coords, attrs=attrs)
