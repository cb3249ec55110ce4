"""Fabrication tolerances: how much the built devices spread, and which tolerance is to
blame.

Each toleranced parameter has a distribution about the device's value: `normal` with a
standard deviation `sigma`, or `uniform` within +- `half_width` (a quantity with its unit,
or a percentage of the nominal value, '5 %'); one draw may set several `paths` (one
film, one thickness error), and `correlations` give the correlation matrix of groups of
normal tolerances (`tolerance_draws`). The inner analyses are evaluated at
- `samples` Monte-Carlo devices (seeded): the distribution of every output (mean,
  standard deviation, 5/50/95 % quantiles) and the yield, the fraction of devices that
  meet the `spec` (bounds on outputs, in the outputs' units);
- a Saltelli design of `sobol.samples` x (D + 2) devices (SALib; D factors, a correlated
  group one factor): first-order and total
  Sobol indices of each output, with 95 % confidence intervals (normal distributions as
  such, uniform ones over their range);
- optionally `morris.trajectories` Morris trajectories (SALib; a normal tolerance is
  screened over +- 2 sigma): mu* and sigma of the elementary effects.
Every sample starts from the nominal design's solution. A failed sample is counted: the
yield is given over the devices that could be evaluated and, as a lower bound, counting
failures as out of spec; Sobol and Morris indices are computed only when every one of
their samples succeeded (they cannot use incomplete designs)."""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from typing import Annotated

import numpy as np
from flapopt.problems import tolerance_draws as draws
from flapopt.problems.execution import ExecutorSetting, executor_of, run_plan
from flapopt.problems.inner import Analyses, analysis_of
from flapopt.problems.point_coordinates import device_point
from flapopt.problems.tolerance_draws import factor_count
from flapopt.problems.tolerance_settings import CorrelationSetting, ToleranceSetting
from flapopt.problems.tolerance_values import (
    check_distinct,
    correlations_of,
    tolerance_entry,
    tolerance_of,
)
from flapopt.problems.tuned_point import TuneSetting
from pydantic import Field, model_validator

from flapopt import plots, publish
from flapopt.console import say
from flapopt.optimize.executors import DaskExecutor, SerialExecutor
from flapopt.optimize.sweep import MAX_POINTS, PointRecord, finite_or_none, sample_plan
from flapopt.optimize.sweep_output import point_entry, tidy_table, variable_attributes
from flapopt.results import Result
from flapopt.schema import ConfigError, FieldError, Names, Seed, StrictModel
from flapopt.units import excerpt

NEEDS_DEVICE = True
CHECKPOINTS = True     # every finished point is kept; --resume continues


class SpecSetting(StrictModel):
    """An output's acceptable range, in the output's unit: `min`, `max` or both."""

    output: str
    """The output bounded, one of the study's outputs."""
    min: float | None = None
    """The least acceptable value of the output, in its unit."""
    max: float | None = None
    """The largest acceptable value of the output, in its unit."""

    @model_validator(mode="after")
    def _a_range(self) -> SpecSetting:
        if self.min is None and self.max is None:
            raise ValueError("expected `min`, `max` or both")
        if self.min is not None and self.max is not None and not self.min < self.max:
            raise FieldError("max", f"expected max > min (got min {self.min:g}, max "
                             f"{self.max:g})")
        return self


#: SALib's confidence intervals are bootstrap intervals from 100 resamples, with
#: replacement, of the N base samples (Sobol) or the r trajectories (Morris); N or r items
#: have C(2N-1, N) distinct resamples, fewer than 100 for N <= 4 (N = 1 gives an interval of
#: width zero), so an interval is an artefact of the resampling below 5
MIN_BOOTSTRAP_ITEMS = 5


class SobolSetting(StrictModel):
    """`samples` base samples N of the Saltelli design (N x (D + 2) devices): 0 (none) or
    a power of two of at least MIN_BOOTSTRAP_ITEMS (the balance of Sobol' points needs a
    power of two)."""

    samples: Annotated[int, Field(ge=0, le=8192)] = 0
    """Base samples N of the Saltelli design of the Sobol indices (N x (D + 2) devices, D
    factors): 0 for none, else a power of two from 8."""

    @model_validator(mode="after")
    def _power_of_two(self) -> SobolSetting:
        n, smallest = self.samples, 1 << (MIN_BOOTSTRAP_ITEMS - 1).bit_length()
        if n and (n & (n - 1) or n < smallest):
            raise FieldError("samples", f"expected 0 or a power of two from {smallest} "
                             f"({smallest}, {2 * smallest}, {4 * smallest}, ...), got {n}")
        return self


class MorrisSetting(StrictModel):
    """`trajectories` r (r x (D + 1) devices): 0 (none) or at least MIN_BOOTSTRAP_ITEMS;
    `levels` of the grid, even (SALib's sampling is biased otherwise)."""

    trajectories: Annotated[int, Field(ge=0, le=1000)] = 0
    levels: Annotated[int, Field(ge=2, le=20, multiple_of=2)] = 4

    @model_validator(mode="after")
    def _enough(self) -> MorrisSetting:
        if 0 < self.trajectories < MIN_BOOTSTRAP_ITEMS:
            raise FieldError("trajectories", f"expected 0 or at least {MIN_BOOTSTRAP_ITEMS} "
                             "(fewer give no meaningful confidence interval of mu*)")
        return self


class Settings(StrictModel):
    """`samples` Monte-Carlo devices: 0 (with a Sobol or Morris design) or at least 2 (a
    spread needs two); every design together at most MAX_POINTS devices, as a sweep."""

    analysis: Analyses
    """The inner analysis evaluated for every device, or a list of them evaluated side by side."""
    tune: TuneSetting | None = None
    """Each device's drive tuned by its own drive NLP (`tuned_point`)."""
    tolerances: Annotated[list[ToleranceSetting], Field(min_length=1, max_length=40)]
    """The fabrication tolerances, each drawn about the device's value."""
    correlations: list[CorrelationSetting] = []
    """Groups of normal tolerances whose draws are correlated; tolerances in no group are drawn
    independently."""
    samples: Annotated[int, Field(ge=0, le=MAX_POINTS)] = 200
    """Monte-Carlo devices, whose outputs give the spread and the yield."""
    seed: Seed = 0
    """Seed of every design's draws (Monte-Carlo, Sobol, Morris): the same seed gives the same
    devices."""
    outputs: Names | None = None
    """The outputs of the inner analysis reported; none for all of them."""
    spec: list[SpecSetting] = []
    """Acceptable ranges of outputs: the yield is the fraction of Monte-Carlo devices within every
    one."""
    sobol: SobolSetting = SobolSetting()
    """A Saltelli design for first-order and total Sobol indices of each output."""
    morris: MorrisSetting = MorrisSetting()
    """Morris trajectories for screening the tolerances by their elementary effects."""
    executor: ExecutorSetting = ExecutorSetting()
    """Where the devices run."""

    @model_validator(mode="after")
    def _designs(self) -> Settings:
        if self.samples == 1:
            raise FieldError("samples", "expected 0 or at least 2 (one device has no spread)")
        if not (self.samples or self.sobol.samples or self.morris.trajectories):
            raise FieldError("samples", "0 Monte-Carlo samples and no sobol or morris "
                             "design: nothing to evaluate")
        if self.spec and not self.samples:
            raise FieldError("spec", "a yield is counted over the Monte-Carlo samples; "
                             "expected samples >= 2")
        d = factor_count(len(self.tolerances),
                         [len(c.tolerances) for c in self.correlations])
        devices = {"samples": self.samples, "sobol.samples": self.sobol.samples * (d + 2),
                   "morris.trajectories": self.morris.trajectories * (d + 1)}
        if 1 + sum(devices.values()) > MAX_POINTS:
            largest = max(devices, key=devices.__getitem__)
            raise FieldError(largest, f"{1 + sum(devices.values())} devices in all "
                             f"({', '.join(f'{n} for {k}' for k, n in devices.items() if n)}"
                             f", 1 nominal); at most {MAX_POINTS}")
        return self


def prepared(study):
    s = study.settings
    inners, analysis = analysis_of(study, s.analysis, "settings.analysis", s.tune)
    available = analysis.outputs()
    names_out = s.outputs or list(available)
    for k, name in enumerate(names_out):
        if name not in available:
            raise ConfigError(f"{study.path}: settings.outputs.{k}: the analyses report no "
                              f"{excerpt(name)}; expected one of {list(available)}")
    for k, spec in enumerate(s.spec):
        if spec.output not in names_out:
            raise ConfigError(f"{study.path}: settings.spec.{k}.output: {excerpt(spec.output)}"
                              f" is not one of the outputs {names_out}")
    tolerances = [tolerance_of(study, analysis, t, f"{study.path}: settings.tolerances.{k}")
                  for k, t in enumerate(s.tolerances)]
    check_distinct(tolerances, f"{study.path}: settings.tolerances")
    correlations = correlations_of(study, tolerances)
    return inners, analysis, {n: available[n] for n in names_out}, tolerances, correlations


def check(study) -> None:
    prepared(study)


def point_context(study) -> tuple:
    """What evaluates the devices, built from the study alone (in any process)."""
    _, analysis, _, _, _ = prepared(study)
    return analysis, device_point(study, "settings.tolerances"), []


@dataclass(frozen=True)
class ToleranceSolution:
    """What a tolerance study computed: the nominal device and every drawn device (Monte
    Carlo, and the Sobol and Morris designs), each evaluated by the inner analysis."""

    inners: list
    """The inner analyses (their problem kinds and settings)."""
    outputs: dict[str, str]
    """The outputs reported, with their units."""
    tolerances: list
    """The tolerance draws (paths, nominal values, units)."""
    correlations: list
    """The correlated groups of draws."""
    designs: dict[str, np.ndarray]
    """The standardised variates of each sampling design (monte_carlo, sobol, morris) as
    drawn."""
    rows: list[tuple[str, np.ndarray]]
    """Each drawn device's design and variates, in plan order after the nominal."""
    executor: SerialExecutor | DaskExecutor
    """What evaluated the devices."""
    records: list[PointRecord]
    """The nominal device's record, then each drawn device's."""
    resumed: int
    """How many records came from the checkpoint."""
    wall_time: float
    """Seconds the plan took [s]."""


def solve(study) -> ToleranceSolution:
    """Draw the devices and evaluate the nominal and every drawn one (resuming from the
    checkpoint if asked)."""
    from SALib.sample import morris as morris_sample
    from SALib.sample import sobol as sobol_sample

    s = study.settings
    inners, analysis, outputs, tolerances, correlations = prepared(study)
    paths = [path for t in tolerances for path in t.paths]
    # standardised variates (as SALib designed them: Morris analyses its own grid)
    designs = {"monte_carlo": draws.monte_carlo(tolerances, correlations, s.samples, s.seed)}
    if s.sobol.samples:
        designs["sobol"] = sobol_sample.sample(
            draws.salib_problem(tolerances, correlations), s.sobol.samples,
            calc_second_order=False, seed=s.seed)
    if s.morris.trajectories:
        designs["morris"] = morris_sample.sample(
            draws.salib_problem(tolerances, correlations, True), s.morris.trajectories,
            s.morris.levels, seed=s.seed)
    rows = [(name, row) for name, design in designs.items() for row in (
        design if name == "monte_carlo" else draws.correlated(design, correlations))]
    nominal = {path: value for t in tolerances
               for path, value in zip(t.paths, t.nominal, strict=True)}
    plan = sample_plan(nominal, draws.parameter_values(tolerances, np.array(
        [row for _, row in rows]).reshape(len(rows), len(tolerances))),
        s.executor.chunk_size or 16)
    executor = executor_of(s.executor, study.execution)
    say(f"tolerances of {len(paths)} parameters ({len(tolerances)} draws"
        + (f", {len(correlations)} correlated groups" if correlations else "")
        + f"): {len(plan) - 1} devices ("
        + ", ".join(f"{len(d)} {n.replace('_', '-')}" for n, d in designs.items())
        + f"), {'+'.join(i.problem for i in inners)} at each ({executor.kind}"
        + (f", {executor.workers} workers)" if executor.kind == "dask" else ")"))
    clock = time.perf_counter()
    records, resumed = run_plan(study, plan, "flapopt.problems.tolerance.point_context",
                                executor, "devices")
    wall = time.perf_counter() - clock
    return ToleranceSolution(inners, outputs, tolerances, correlations, designs, rows,
                             executor, records, resumed, wall)


def report(study, solution: ToleranceSolution) -> Result:
    """The summary (statistics, yield, Sobol and Morris indices), samples.csv,
    samples.nc and the figures (failed when the nominal or every Monte-Carlo device
    failed)."""
    from SALib.analyze import morris as morris_analyze
    from SALib.analyze import sobol as sobol_analyze

    s = study.settings
    inners, outputs, tolerances = solution.inners, solution.outputs, solution.tolerances
    correlations, designs, rows = solution.correlations, solution.designs, solution.rows
    executor, records, resumed = solution.executor, solution.records, solution.resumed
    wall = solution.wall_time
    paths = [path for t in tolerances for path in t.paths]
    nominal_record, sampled = records[0], records[1:]
    if not nominal_record.outcome.ok:
        result = Result({"study": study.name, "problem": "tolerance",
                         "nominal": point_entry(nominal_record)})
        return result.failed(f"the nominal design failed: {nominal_record.outcome.status}")
    by_design: dict[str, list] = {name: [] for name in designs}
    for (name, _), record in zip(rows, sampled, strict=True):
        by_design[name].append(record)
    mc = by_design["monte_carlo"]
    values = {name: np.array([np.nan if r.outcome.outputs.get(name) is None
                              else r.outcome.outputs[name] for r in mc]) for name in outputs}
    failed = sum(not r.outcome.ok for r in mc)
    summary = {
        "study": study.name, "device": study.device.config.name, "problem": "tolerance",
        "analysis": "+".join(i.problem for i in inners),
        "tolerances": [tolerance_entry(t) for t in tolerances],
        **({"correlations": [{"name": c.name, "tolerances": [tolerances[k].name
                                                             for k in c.members],
                              "matrix": c.matrix.tolist()} for c in correlations]}
           if correlations else {}),
        "units": outputs,
        "executor": {"kind": executor.kind, "workers": executor.workers,
                     "wall_time_s": round(wall, 3), "resumed_points": resumed,
                     "computed_points": len(records) - resumed,
                     "seconds_per_point": round(sum(r.seconds for r in records)
                                                / max(len(records), 1), 4)},
        "nominal": {n: nominal_record.outcome.outputs.get(n) for n in outputs},
        "monte_carlo": {"samples": len(mc), "failed": failed, "seed": s.seed,
                        "statistics": {n: _statistics(v) for n, v in values.items()}},
    }
    if s.spec:
        summary["yield"] = _yield(s.spec, values, failed, len(mc))
    for name, analyze, problem in (
            ("sobol", sobol_analyze, draws.salib_problem(tolerances, correlations)),
            ("morris", morris_analyze, draws.salib_problem(tolerances, correlations, True))):
        if name not in designs:
            continue
        group = by_design[name]
        bad = sum(not r.outcome.ok for r in group)
        entry: dict = {"samples": len(group), "failed": bad}
        if bad:
            entry["indices"] = None
            entry["note"] = f"not computed: {bad} of {len(group)} samples failed"
            publish.note(f"{name} indices not computed: {bad} samples failed")
        else:
            entry["indices"], notes = {}, {}
            for out in outputs:
                y = np.array([np.nan if r.outcome.outputs.get(out) is None
                              else r.outcome.outputs[out] for r in group])
                entry["indices"][out], notes[out] = _indices(
                    name, analyze, problem, designs[name], y, s.seed, s.morris.levels)
            notes = {out: note for out, note in notes.items() if note}
            if notes:
                entry["notes"] = notes
                publish.note(f"{name} indices of {', '.join(notes)}: see `notes` in "
                             "summary.json")
        summary[name] = entry
    result = Result(summary)
    units = {path: unit for t in tolerances for path, unit in zip(t.paths, t.units,
                                                                  strict=True)}
    header, table = tidy_table(sampled, paths, outputs, [], units)
    result.table("samples.csv", ["design", *header], [[name, *row] for (name, _), row in
                                                       zip(rows, table, strict=True)])
    result.dataset("samples.nc", _samples_dataset(study, rows, sampled, outputs, units))
    if failed == len(mc) and mc:
        return result.failed("every Monte-Carlo device failed (see samples.csv)")
    if mc:
        result.figure("distributions.png", _histograms(study, values, outputs, summary, s.spec))
    shown = {out: entries for out, entries in
             (summary.get("sobol", {}).get("indices") or {}).items() if entries}
    if shown:
        result.figure("sobol.png", _sobol_figure(
            study, shown, list(dict.fromkeys(draws.factor_names(tolerances, correlations)))))
    return result


def _samples_dataset(study, rows, records, outputs: dict[str, str], units: dict[str, str]):
    """Every sampled device along one `sample` dimension: its design (monte_carlo, sobol,
    morris), parameter values, outputs (NaN where it failed) and status."""
    import xarray as xr

    data: dict[str, tuple] = {path: ("sample", np.array([r.coords[path] for r in records]),
                                     {"units": unit or "1", "long_name": f"{path} as drawn"})
                              for path, unit in units.items()}
    for name, unit in outputs.items():
        data[name] = ("sample", np.array([np.nan if r.outcome.outputs.get(name) is None
                                          else r.outcome.outputs[name] for r in records]),
                      variable_attributes(name, unit))
    data["ok"] = ("sample", np.array([r.outcome.ok for r in records]),
                  {"long_name": "device converged and verified"})
    data["status"] = ("sample", np.array([r.outcome.status for r in records], dtype=str),
                      {"long_name": "solver status"})
    data["design"] = ("sample", np.array([name for name, _ in rows], dtype=str),
                      {"long_name": "the sampling design that drew the device (monte_carlo, "
                                    "sobol, morris)"})
    return xr.Dataset(data, attrs={"study": study.name, "device": study.device.config.name})


def _statistics(values: np.ndarray) -> dict:
    good = values[np.isfinite(values)]
    if not good.size:
        return {"n": 0}
    q5, q50, q95 = np.quantile(good, [0.05, 0.5, 0.95])
    return {"n": int(good.size), "mean": float(good.mean()),
            "std": float(good.std(ddof=1)) if good.size > 1 else None,
            "p5": float(q5), "p50": float(q50), "p95": float(q95),
            "min": float(good.min()), "max": float(good.max())}


def _yield(specs, values: dict[str, np.ndarray], failed: int, total: int) -> dict:
    meets = np.ones(total, dtype=bool)
    evaluated = np.ones(total, dtype=bool)
    for spec in specs:
        v = values[spec.output]
        evaluated &= np.isfinite(v)
        ok = np.isfinite(v)
        if spec.min is not None:
            ok &= v >= spec.min
        if spec.max is not None:
            ok &= v <= spec.max
        meets &= ok
    n = int(evaluated.sum())
    return {"spec": [sp.model_dump() for sp in specs],
            "of_evaluated": None if n == 0 else float(meets.sum() / n),
            "lower_bound": float(meets.sum() / total) if total else None,
            "evaluated": n, "failed": failed}


def _indices(name: str, analyze, problem: dict, X: np.ndarray, Y: np.ndarray, seed: int,
             levels: int) -> tuple[dict | None, str]:
    """The Sobol or Morris indices of one output (with the Morris grid's `levels`) and a
    note: None and why when the output is missing at a sample or constant (no variance
    to apportion), what SALib or numpy warned about otherwise ('' when nothing)."""
    if not np.isfinite(Y).all():
        return None, "not computed: the output is missing at some samples"
    if name == "sobol" and np.ptp(Y) == 0:
        return None, "not computed: the output is the same at every sample (no variance)"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with np.errstate(all="warn"):
            if name == "sobol":
                r = analyze.analyze(problem, Y, calc_second_order=False, seed=seed)
                keys: tuple[str, ...] = ("S1", "S1_conf", "ST", "ST_conf")
            else:
                r = analyze.analyze(problem, X, Y, num_levels=levels, seed=seed)
                keys = ("mu_star", "sigma", "mu_star_conf")
    factors = dict.fromkeys(problem.get("groups", problem["names"]))   # SALib's order
    indices = {p: {key: finite_or_none(float(r[key][k])) for key in keys}
               for k, p in enumerate(factors)}
    return indices, "; ".join(dict.fromkeys(str(w.message) for w in caught))


def _histograms(study, values: dict[str, np.ndarray], outputs: dict[str, str], summary,
                specs):
    shown = list(values)[:6]
    fig, axes = plots.figure(len(shown), height=2.2, sharex=False)
    for ax, name in zip(axes, shown, strict=True):
        v = values[name][np.isfinite(values[name])]
        ax.hist(v, bins=min(40, max(8, v.size // 8)), color="tab:blue", alpha=0.75)
        nominal = summary["nominal"].get(name)
        if nominal is not None:
            ax.axvline(nominal, color="k", lw=1.2, label="nominal")
        for spec in specs:
            if spec.output == name:
                for bound in (spec.min, spec.max):
                    if bound is not None:
                        ax.axvline(bound, color="tab:red", ls="--", lw=1.0, label="spec")
        ax.set_xlabel(f"{name} ({outputs[name]})", fontsize=8)
        ax.set_ylabel("devices", fontsize=8)
    title = f"{study.device.config.name}: spread over fabrication tolerances"
    if "yield" in summary and summary["yield"]["of_evaluated"] is not None:
        title += f" (yield {100 * summary['yield']['of_evaluated']:.1f} %)"
    plots.finish(fig, title)
    return fig


def _sobol_figure(study, indices: dict, paths: list[str]):
    outputs = list(indices)[:6]
    fig, axes = plots.figure(len(outputs), height=max(2.0, 0.3 * len(paths) + 0.8),
                             width=7.0, sharex=False)
    y = np.arange(len(paths))[::-1]
    for ax, out in zip(axes, outputs, strict=True):
        s1, st = ([np.nan if indices[out][p][key] is None else indices[out][p][key]
                   for p in paths] for key in ("S1", "ST"))
        ax.barh(y + 0.2, st, height=0.4, color="tab:orange", label="total ST")
        ax.barh(y - 0.2, s1, height=0.4, color="tab:blue", label="first order S1")
        ax.set_yticks(y, paths, fontsize=7)
        ax.set_title(out, fontsize=9)
        ax.set_xlim(0, 1.05)
    plots.finish(fig, f"{study.device.config.name}: Sobol indices of the tolerances")
    return fig


def headline(summary: dict) -> list[str]:
    lines = []
    stats = summary.get("monte_carlo", {}).get("statistics", {})
    for name, st in stats.items():
        if st.get("n", 0) > 1:
            lines.append(f"{name}: {st['mean']:.4g} +- {st['std']:.3g} "
                         f"({st['p5']:.4g} .. {st['p95']:.4g}, 90 %)")
    if "yield" in summary:
        y = summary["yield"]
        lines.append(f"yield {100 * y['of_evaluated']:.1f} % of {y['evaluated']} evaluated"
                     if y["of_evaluated"] is not None else "yield: no device evaluated")
    sobol = {out: entries for out, entries in
             (summary.get("sobol", {}).get("indices") or {}).items() if entries}
    if sobol:
        for out, entries in list(sobol.items())[:3]:
            totals = {p: e["ST"] for p, e in entries.items() if e["ST"] is not None}
            if totals:
                top = max(totals, key=totals.__getitem__)
                lines.append(f"{out}: largest total Sobol index {top} (ST {totals[top]:.2f})")
    return lines
