"""Tolerance settings in SI, shared by the tolerance kind and robust design: each
tolerance's paths checked against the device and the inner analysis with its width in
SI, the correlation groups, and a tolerance's entry in a summary."""

from __future__ import annotations

import math

import numpy as np
from flapopt.problems.point_coordinates import path_unit, point_path_unit, si_value
from flapopt.problems.tolerance_draws import Correlation, Tolerance
from flapopt.problems.tolerance_settings import CorrelationSetting, ToleranceSetting

from flapopt.schema import ConfigError
from flapopt.units import excerpt


def _width(setting: ToleranceSetting, nominal: float, unit: str, field: str) -> float:
    text = setting.sigma if setting.distribution == "normal" else setting.half_width
    assert text is not None   # the schema asks for sigma (normal) or half_width (uniform)
    if isinstance(text, str) and text.strip().endswith("%"):
        try:
            percent = float(text.strip()[:-1])
        except ValueError:
            raise ConfigError(f"{field}: expected a percentage such as '5 %', got "
                              f"{excerpt(text)}") from None
        width = abs(nominal) * percent / 100
    else:
        width = si_value(text, unit, field)
    if not (math.isfinite(width) and width > 0):
        raise ConfigError(f"{field}: expected a positive width, got {excerpt(text)}")
    return width


def check_distinct(tolerances: list[Tolerance], field: str) -> None:
    """No path set by two tolerances, no name given to two; errors name the field."""
    paths = [path for t in tolerances for path in t.paths]
    repeated = sorted({p for p in paths if paths.count(p) > 1})
    if repeated:
        raise ConfigError(f"{field}: {repeated[0]!r} appears twice")
    names = [t.name for t in tolerances]
    if len(set(names)) < len(names):
        k = next(k for k, n in enumerate(names) if names.index(n) < k)
        raise ConfigError(f"{field}.{k}.name: {excerpt(names[k])} names another tolerance "
                          "too")


def tolerance_of(study, analysis, t: ToleranceSetting, field: str) -> Tolerance:
    """A tolerance setting in SI, its paths checked against the device and the inner
    analysis; errors name the field."""
    nominal, widths, units = [], [], []
    which = "sigma" if t.distribution == "normal" else "half_width"
    for j, path in enumerate(t.targets):
        where = f"{field}.path" if t.path is not None else f"{field}.paths.{j}"
        if path not in study.device.parameters:
            raise ConfigError(f"{where}: {excerpt(path)} is not a numeric parameter of the "
                              "device")
        point_path_unit(study, analysis, path, where)
        unit = path_unit(path, study.device, where) or ""
        nominal.append(study.device.parameters[path])
        widths.append(_width(t, nominal[-1], unit, f"{field}.{which}"))
        units.append(unit)
    return Tolerance(t.label, t.distribution, tuple(t.targets), tuple(nominal),
                     tuple(widths), tuple(units), t.why)


def correlations_of(study, tolerances: list[Tolerance],
                  settings: list[CorrelationSetting] | None = None,
                  where_given: str = "settings.correlations") -> list[Correlation]:
    """The correlation groups (`settings`, default the study's `correlations`, given at
    `where_given`), each of distinct normal tolerances named in the study, no tolerance
    in two groups; errors name the field."""
    names = [t.name for t in tolerances]
    grouped: dict[str, int] = {}
    groups: list[Correlation] = []
    given = study.settings.correlations if settings is None else settings
    for k, c in enumerate(given):
        field = f"{study.path}: {where_given}.{k}"
        members = []
        for j, name in enumerate(c.tolerances):
            where = f"{field}.tolerances.{j}"
            if name not in names:
                raise ConfigError(f"{where}: no tolerance is named {excerpt(name)}; expected "
                                  f"one of {names}")
            if name in c.tolerances[:j]:
                raise ConfigError(f"{where}: {excerpt(name)} appears twice")
            if name in grouped:
                raise ConfigError(f"{where}: {excerpt(name)} is correlated in "
                                  f"{where_given}.{grouped[name]} already; give one "
                                  "matrix over all of them")
            if tolerances[names.index(name)].distribution != "normal":
                raise ConfigError(f"{where}: {excerpt(name)} is uniform; a correlation "
                                  "matrix correlates normal tolerances")
            grouped[name] = k
            members.append(names.index(name))
        if c.label in names or c.label in [g.name for g in groups]:
            raise ConfigError(f"{field}.name: {excerpt(c.label)} names a tolerance or "
                              "another group too")
        groups.append(Correlation(c.label, tuple(members), np.array(c.matrix, dtype=float)))
    return groups


def tolerance_entry(t: Tolerance) -> dict:
    """A tolerance in the summary (SI): one path with its nominal value and width, or
    `paths` with a value and width per path."""
    width = "sigma" if t.distribution == "normal" else "half_width"
    entry: dict = {"name": t.name, "distribution": t.distribution}
    if len(t.paths) == 1:
        entry.update(path=t.paths[0], nominal=t.nominal[0], **{width: t.width[0]},
                     unit=t.units[0] or "1")
    else:
        entry.update(paths=list(t.paths), nominal=list(t.nominal), **{width: list(t.width)},
                     unit=[u or "1" for u in t.units])
    return {**entry, "why": t.why}
