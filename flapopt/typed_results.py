"""Typed results: what a run returns in Python and what `load_result` reads back from a
result folder, the same object either way.

A result has its summary (the summary.json mapping), its tables (pandas DataFrames, the
unit of each column in `frame.attrs["units"]`), its NetCDF datasets (xarray), its texts
(a device file it wrote) and its figures (matplotlib Figures; read back from a folder,
the PNG shown in a Figure). `get(name, units=...)` gives a number of the summary or a
column of the main table in SI, or in the units asked for, in the manner of OpenMDAO's
`get_val(units=)`:

    orbit.get("peak_mean_lift")              # 1.265e-05 (N)
    orbit.get("peak_mean_lift", units="uN")  # 12.65
    orbit.get("at_peak.phase", units="deg")

Names are found with or without the unit that ends a key in the summary and in the
tables (`mean_lift [uN]`; the keys of summaries and of earlier tables, `mean_lift_uN`):
`unit_of` reads both conventions, `name [unit]` and the unit suffixes in `SUFFIX_UNITS`.
The kinds' own classes add what their results hold (`OrbitResult.points`,
`DesignResult.optimum`, `SweepResult.to_xarray`, ...)."""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, ClassVar

from flapopt.outputs import UNITS
from flapopt.results import Result
from flapopt.schema import ConfigError

#: unit suffixes of summary keys (`mean_lift_uN`) -> the unit (pint): the labels of the
#: output catalogue's units (`flapopt.outputs.UNITS`, but `m`, which too many names end
#: in) and the suffixes of summary keys outside it (`wall_time_s`, `mass_budget_mg`)
SUFFIX_UNITS = {
    **{label: unit.display for label, unit in UNITS.items() if label != "m"},
    "rad": "rad", "Hz": "Hz", "s": "s", "seconds": "s", "mg": "mg",
}
#: units a heading shows that pint knows by another name
PINT_NAMES = {"mvar": "mV*A"}
_BRACKETS = re.compile(r"^(?P<name>.*\S)\s*\[(?P<unit>[^\]]*)\]$")


def unit_of(key: str) -> tuple[str, str | None]:
    """(name, unit) of a summary key or column header: `name [unit]`, or a name ending
    in a unit suffix of `SUFFIX_UNITS` (`mean_lift_uN` -> ('mean_lift', 'uN'), and
    `mean_lift_uN [uN]` too); (key, None) when it names no unit."""
    match = _BRACKETS.match(key)
    if match:
        name, unit = match["name"], match["unit"] or "1"
        stem, suffix = unit_of(name)          # 'mean_lift_uN [uN]' is mean_lift in uN
        return (stem if suffix == SUFFIX_UNITS.get(unit, unit) else name), unit
    for suffix in sorted(SUFFIX_UNITS, key=len, reverse=True):
        if key.endswith(f"_{suffix}") and len(key) > len(suffix) + 1:
            return key[:-len(suffix) - 1], SUFFIX_UNITS[suffix]
    return key, None


def convert(value: Any, unit: str | None, units: str | None) -> Any:
    """A number or array given in `unit`: in SI (units None), or in `units`."""
    import numpy as np

    from flapopt.units import ureg

    if unit is None:
        if units not in (None, "1", ""):
            raise ConfigError(f"units: {units!r} asked for a value that has no unit")
        return value
    quantity = ureg.Quantity(np.asarray(value, dtype=float), PINT_NAMES.get(unit, unit))
    converted = quantity.to_base_units() if units is None else quantity.to(units)
    magnitude = converted.magnitude
    return float(magnitude) if np.ndim(magnitude) == 0 else magnitude


def flatten(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The summary's numbers and strings by dotted key (lists left whole)."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        if isinstance(value, Mapping):
            out.update(flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


class StudyResult:
    """The result of one study (see the module text). `folder` is where it was written
    or read, None for a run kept in memory."""

    #: the table `get` and `to_pandas` use by default (None: the first)
    MAIN_TABLE: ClassVar[str | None] = None
    #: the figure `plot` returns by default (None: the first)
    MAIN_FIGURE: ClassVar[str | None] = None

    def __init__(self, summary: dict[str, Any], config: dict[str, Any],
                 tables: Mapping[str, Any], figures: Mapping[str, Any],
                 texts: Mapping[str, str | Path], datasets: Mapping[str, Any],
                 folder: Path | None = None) -> None:
        self.summary = summary
        self.config = config
        self.folder = folder
        self._tables = dict(tables)
        self._figures = dict(figures)
        self._texts = dict(texts)
        self._datasets = dict(datasets)

    # -- what it holds ---------------------------------------------------------------
    @property
    def name(self) -> str:
        return str(self.config.get("study", ""))

    @property
    def problem(self) -> str:
        return str(self.config.get("problem", ""))

    @property
    def tables(self) -> list[str]:
        """The names of its tables (CSV files)."""
        return list(self._tables)

    @property
    def figures(self) -> list[str]:
        """The names of its figures (PNG files)."""
        return list(self._figures)

    @property
    def texts(self) -> list[str]:
        """The names of its texts (e.g. optimal_device.yaml)."""
        return list(self._texts)

    @property
    def datasets(self) -> list[str]:
        """The names of its datasets (NetCDF files)."""
        return list(self._datasets)

    def table(self, name: str | None = None):
        """A table as a pandas DataFrame (values as written: the unit of each column in
        `attrs["units"]`); the main table by default."""
        import pandas as pd

        key = self._pick(name, self._tables, self.MAIN_TABLE, "table")
        found = self._tables[key]
        if isinstance(found, Path):
            frame = pd.read_csv(found)
        else:
            header, rows = found
            frame = pd.DataFrame([list(row) for row in rows], columns=list(header))
            frame = frame.apply(_as_read)
        frame.attrs["units"] = {column: unit_of(str(column))[1] for column in frame.columns}
        return frame

    def to_pandas(self, name: str | None = None):
        """The main table (or the one named) as a DataFrame, as `table`."""
        return self.table(name)

    def dataset(self, name: str | None = None):
        """A dataset (NetCDF file) as an xarray Dataset, units in each variable's attrs."""
        key = self._pick(name, self._datasets, None, "dataset")
        found = self._datasets[key]
        if isinstance(found, Path):
            import xarray as xr

            with xr.open_dataset(found) as opened:
                return opened.load()
        return found

    def to_xarray(self, name: str | None = None):
        """The gridded data as an xarray Dataset (a sweep's grid); TypeError for a result
        that has none (use `to_pandas`)."""
        if not self._datasets:
            raise TypeError(f"a {self.problem} result has no gridded data; its tables "
                            f"{self.tables} are DataFrames (to_pandas)")
        return self.dataset(name)

    def text(self, name: str) -> str:
        """A text it wrote (a device file)."""
        key = self._pick(name, self._texts, None, "text")
        found = self._texts[key]
        return found.read_text() if isinstance(found, Path) else found

    def figure(self, name: str | None = None):
        """A figure (matplotlib Figure): the one the run drew, or, read back from a
        folder, its PNG shown in a Figure."""
        key = self._pick(name, self._figures, self.MAIN_FIGURE, "figure")
        found = self._figures[key]
        if not isinstance(found, Path):
            return found
        from matplotlib.figure import Figure
        from matplotlib.image import imread

        image = imread(found)
        height, width = image.shape[:2]
        fig = Figure(figsize=(width / 100, height / 100), dpi=100)
        axes = fig.add_axes((0, 0, 1, 1))
        axes.imshow(image)
        axes.set_axis_off()
        return fig

    def plot(self, name: str | None = None):
        """Its main figure (or the one named), a matplotlib Figure (a notebook shows it)."""
        return self.figure(name)

    # -- numbers -----------------------------------------------------------------------
    def get(self, name: str, units: str | None = None, *, table: str | None = None) -> Any:
        """A number of the summary (by dotted key, with or without its unit suffix:
        `peak_mean_lift`, `at_peak.phase_deg`) or else a column of the main table (or of
        `table`) as an array, in SI or in `units`; KeyError listing what there is."""
        if table is None:
            found = self._find(name, flatten(self.summary))
            if found is not None:
                value, unit = found
                if isinstance(value, list):
                    if not all(isinstance(v, int | float) and not isinstance(v, bool)
                               for v in value):
                        return value           # a list of records (e.g. `points`) as is
                    import numpy as np

                    value = np.asarray(value, dtype=float)
                return value if isinstance(value, str | bool) or value is None else \
                    convert(value, unit, units)
        if self._tables:
            frame = self.table(table)
            found = self._find(name, {str(c): c for c in frame.columns})
            if found is not None:
                column, unit = found
                return convert(frame[column].to_numpy(), unit, units)
        looked = table or (self.MAIN_TABLE if self.MAIN_TABLE in self._tables
                           else next(iter(self._tables), None))
        raise KeyError(f"{name!r}: not in the summary of {self.name!r} nor in its table "
                       f"{looked!r}; its summary has {sorted(flatten(self.summary))[:40]}")

    @staticmethod
    def _find(name: str, entries: Mapping[str, Any]) -> tuple[Any, str | None] | None:
        if name in entries:
            return entries[name], unit_of(name)[1]
        for key, value in entries.items():
            stem, unit = unit_of(key)
            if stem == name and unit is not None:
                return value, unit
        return None

    @staticmethod
    def _pick(name: str | None, items: Mapping[str, Any], main: str | None,
              what: str) -> str:
        if name is None:
            name = main if main in items else next(iter(items), None)
            if name is None:
                raise KeyError(f"this result has no {what}")
        if name not in items:
            stems = {Path(key).stem: key for key in items}
            if name in stems:
                return stems[name]
            raise KeyError(f"no {what} {name!r}; there are {sorted(items)}")
        return name

    # -- display -----------------------------------------------------------------------
    def headline(self) -> list[str]:
        """The lines `flapopt run` prints for it."""
        from flapopt.problems import KINDS

        return list(KINDS[self.problem].headline(self.summary)) if self.problem in KINDS \
            else []

    def __repr__(self) -> str:
        where = f" in {self.folder}" if self.folder is not None else ""
        lines = [f"<{type(self).__name__} {self.name!r} ({self.problem}){where}>"]
        lines += [f"  {line}" for line in self.headline()]
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        import html

        items = "".join(f"<li>{html.escape(line)}</li>" for line in self.headline())
        files = ", ".join(html.escape(n) for n in self.tables + self.figures)
        return (f"<b>{html.escape(type(self).__name__)}</b> {html.escape(self.name)} "
                f"({html.escape(self.problem)})<ul>{items}</ul><small>{files}</small>")


class OrbitResult(StudyResult):
    """Periodic steady states (problem kinds `periodic`, `simulate`): `points` (one row
    per orbit: drive, frequency, amplitudes, phase, lift, limits, stability) and each
    drive's `trace` over one period."""

    MAIN_TABLE = "points.csv"
    MAIN_FIGURE = "sweep.png"

    @property
    def points(self):
        return self.table("points.csv")

    def traces(self) -> list[str]:
        """The names of the traces (one per drive)."""
        return [name for name in self.tables if name.startswith("trace")]

    def trace(self, name: str | int = 0):
        """One drive's orbit over a period (a DataFrame), by name or position."""
        names = self.traces()
        return self.table(names[name] if isinstance(name, int) else name)


class LinearResult(StudyResult):
    """Modes and frequency response (problem kind `freqresp`): the Bode data per
    environment and coordinate in `bode()`, the summary's modes and resonances."""

    MAIN_TABLE = "freqresp.csv"

    def bode(self, coordinate: str = "phi", environment: str = "air"):
        """frequency (Hz), magnitude (per volt) and phase (deg) of one coordinate."""
        frame = self.table("freqresp.csv")
        stem = f"{environment}_{coordinate}_"
        names = {column: unit_of(column)[0] for column in frame.columns}
        columns = [c for c, name in names.items() if name.startswith(stem)
                   and name[len(stem):] in ("magnitude", "phase")]
        if not columns:
            raise KeyError(f"no Bode data of {coordinate!r} in {environment!r}; columns "
                           f"{list(frame.columns)}")
        frequency = next(c for c, name in names.items() if name == "frequency")
        return frame[[frequency, *columns]]


class DesignResult(StudyResult):
    """An optimisation (problem kind `optimize`): the design table (lower, initial,
    optimal, upper of each variable), the optimum in SI (`optimum`), the ranked
    sensitivities, and the optimal device (`device()`)."""

    MAIN_TABLE = "design.csv"
    MAIN_FIGURE = "orbit.png"

    @property
    def design(self):
        return self.table("design.csv")

    @property
    def optimum(self) -> dict[str, float]:
        """Each design variable's optimal value in SI."""
        frame = self.design
        return {str(row.variable): convert(float(row.optimal), _unit(row.unit), None)
                for row in frame.itertuples()}

    @property
    def sensitivities(self):
        return self.table("sensitivities.csv")

    def device(self):
        """The optimal device (its optimal_device.yaml, loaded as a Device)."""
        return _device_of(self, "optimal_device.yaml")


class SweepResult(StudyResult):
    """A sweep or sensitivity study: the tidy table (one row per point) and, for a
    grid, the Dataset with one dimension per axis (`to_xarray`)."""

    MAIN_TABLE = "sweep.csv"


class ToleranceResult(StudyResult):
    """A tolerance study: one row per device drawn (`samples`), the statistics and
    yields in the summary."""

    MAIN_TABLE = "samples.csv"

    @property
    def samples(self):
        return self.table("samples.csv")


class CalibrationResult(StudyResult):
    """A calibration: the fitted parameters and measurements, and the calibrated device
    (`device()`)."""

    MAIN_TABLE = "parameters.csv"

    @property
    def parameters(self):
        return self.table("parameters.csv")

    @property
    def measurements(self):
        return self.table("measurements.csv")

    def device(self):
        """The calibrated device (its calibrated_device.yaml, loaded as a Device)."""
        return _device_of(self, "calibrated_device.yaml")


def _as_read(column):
    """A column of a table kept in memory typed as reading its CSV types it: numbers
    (with empty cells and None as NaN) when every entry is one, as they are."""
    import pandas as pd

    if column.dtype != object:
        return column
    blank = column.isna() | column.map(lambda v: isinstance(v, str) and not v.strip())
    if column.map(lambda v: isinstance(v, bool)).any():
        return column
    numbers = pd.to_numeric(column.where(~blank), errors="coerce")
    return numbers if not (numbers.isna() & ~blank).any() else column


def _unit(text: Any) -> str | None:
    """A unit column's entry ('' or NaN for none)."""
    if not isinstance(text, str) or not text.strip():
        return None
    return SUFFIX_UNITS.get(text, text)


def _device_of(result: StudyResult, name: str):
    from flapopt.device import Device
    from flapopt.yaml_input import parse_yaml_mapping, read_input_bytes

    found = result._texts.get(name)
    if found is None:
        raise KeyError(f"this result wrote no {name}")
    if isinstance(found, Path):
        return Device.from_document(parse_yaml_mapping(read_input_bytes(found)), found.resolve())
    return Device.from_document(parse_yaml_mapping(found.encode()))


#: the typed result of each problem kind (others: StudyResult)
RESULT_TYPES: dict[str, type[StudyResult]] = {
    "periodic": OrbitResult, "simulate": OrbitResult, "freqresp": LinearResult,
    "optimize": DesignResult, "sweep": SweepResult, "sensitivity": SweepResult,
    "tolerance": ToleranceResult, "calibrate": CalibrationResult,
}


def typed_result(problem: str, result: Result, config: dict[str, Any],
                 folder: Path | None = None) -> StudyResult:
    """The typed result of a run's Result (tables' rows taken once)."""
    import json as json_module

    from flapopt.results import to_json

    tables = {name: (list(header), [list(row) for row in rows])
              for name, (header, rows) in result.tables.items()}
    summary = json_module.loads(to_json(result.summary))
    config = json_module.loads(to_json(config))
    cls = RESULT_TYPES.get(problem, StudyResult)
    return cls(summary, config, tables, result.figures, result.texts, result.datasets,
               folder)


def load_result(folder: str | Path) -> StudyResult:
    """The typed result of a result folder flapopt wrote (summary.json, its CSV, NetCDF,
    PNG and texts, config.resolved.json); ConfigError if it is not one."""
    from flapopt.publish import MANIFEST

    folder = Path(folder)
    try:
        manifest = json.loads((folder / MANIFEST).read_text())
        summary = json.loads((folder / "summary.json").read_text())
        config = json.loads((folder / "config.resolved.json").read_text())["config"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ConfigError(f"{folder}: not a flapopt result folder ({type(err).__name__}: "
                          f"{err})") from None
    if manifest.get("status") != "complete":
        raise ConfigError(f"{folder}: the run that wrote it did not complete (status "
                          f"{manifest.get('status')!r})")
    files = [folder / str(name) for name in manifest.get("files", [])]

    def of(suffixes: Iterable[str]) -> dict[str, Path]:
        return {p.name: p for p in files if p.suffix in suffixes and p.is_file()}

    cls = RESULT_TYPES.get(config.get("problem", ""), StudyResult)
    return cls(summary, config, of([".csv"]), of([".png"]), of([".yaml", ".yml"]),
               of([".nc"]), folder)

