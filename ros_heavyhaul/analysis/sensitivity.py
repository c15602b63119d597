"""``heavyhaul sensitivity``: how much each assumed value moves the results. The parameters' plausible ranges
(each declared with its field in ``physics/parameters.py``; ``scenario.params.plausible_ranges``) span a design from SALib (Morris elementary effects to screen, Sobol indices
for the few that matter); every case runs through the sweep machinery (``analysis/sweep.py``: one process per
case, a local pool or a Dask cluster, resumable), and the outputs are report values.

Layout of ``--out DIR`` (beside the sweep's own ``cases/`` and ``sweep.csv``)::

    DIR/design.json          method, parameters with their ranges, seed, n: a rerun with other ones is refused
    DIR/cases.parquet        every case: its inputs (one column per parameter) and outputs, and status
    DIR/sensitivity.csv      one row per parameter and output: mu_star, mu_star_conf, sigma, mu (Morris) or
                             S1, S1_conf, ST, ST_conf (Sobol)
    DIR/summary.json         per output: the cases used, the 5/50/95 % values over the design, the ranking
    DIR/sensitivity.txt      the text table (also printed)
    DIR/plots/               per output a tornado (the measure ranked) and, for Morris, the mu*-sigma chart
"""

from __future__ import annotations

import fnmatch
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ros_heavyhaul.errors import SensitivityError
from ros_heavyhaul.analysis import speeds
from ros_heavyhaul.analysis.report import Report
from ros_heavyhaul.analysis.sweep import Case, run_sweep
from ros_heavyhaul.scenario.params import all_fields, plausible_ranges
from ros_heavyhaul.scenario.schema import describe_schema, scenario_ranges

# outputs by name: the report value each is (coupler n = rear of vehicle n; wagons 1..N from the front)
ALIASES = {
    "largest_compression_kn": "couplers.largest_compression.kn",
    "largest_compression_coupler": "couplers.largest_compression.coupler",
    "largest_tension_kn": "couplers.largest_tension.kn",
    "largest_tension_coupler": "couplers.largest_tension.coupler",
    "latest_brake_start_s": "brake.latest_brake_start.t_s",
    "latest_release_start_s": "brake.latest_release_start.t_s",
    "mean_bc_final_kpa": "brake.mean_bc_final_kpa",
    "stop_distance_m": "stop.distance_m",
    "lowest_ar_kpa": "brake.lowest_ar.kpa",
}
DEFAULT_OUTPUTS = tuple(ALIASES)
# every scalar of the report an output may name as its dotted path (tests/test_sensitivity.py keeps this the
# report's own set)
REPORT_SCALARS = frozenset({
    "sim_time_s", "vehicles", "wagons",
    "brake.threshold_kpa", "brake.application_command_s", "brake.release_command_s", "brake.retracted_kpa",
    "brake.latest_brake_start.wagon", "brake.latest_brake_start.t_s", "brake.latest_release_start.wagon",
    "brake.latest_release_start.t_s", "brake.latest_release_retracted.wagon", "brake.latest_release_retracted.t_s",
    "brake.mean_bc_final_kpa", "brake.lowest_ar.wagon", "brake.lowest_ar.kpa", "brake.lowest_ar.t_s",
    "couplers.largest_tension.kn", "couplers.largest_tension.coupler", "couplers.largest_tension.t_s",
    "couplers.largest_compression.kn", "couplers.largest_compression.coupler", "couplers.largest_compression.t_s",
    "couplers.mean_max_tension_kn", "couplers.mean_max_compression_kn", "couplers.exceedances",
    "couplers.largest_tension.quasi_static_kn", "couplers.largest_tension.dynamic_kn",
    "couplers.largest_compression.quasi_static_kn", "couplers.largest_compression.dynamic_kn",
    *(f"couplers.budget.largest_{part}_{kind}.{k}" for part in ("quasi_static", "dynamic")
      for kind in ("tension", "compression") for k in ("kn", "coupler", "t_s")),
    "couplers.fatigue.sn_exponent", "couplers.fatigue.reference_cycles", "couplers.fatigue.series_rate_hz",
    "couplers.fatigue.largest.coupler", "couplers.fatigue.largest.equivalent_range_kn",
    "couplers.fatigue.largest.cycles",
    "lead.max_speed_kmh", "lead.avg_speed_kmh", "lead.final_speed_kmh", "lead.distance_m", "lead.min_speed_kmh",
    "stop.from_s", "stop.time_s", "stop.distance_m",
    "pacing.rate", "pacing.rounds", "pacing.lag_p50_ms", "pacing.lag_p99_ms", "pacing.lag_max_ms",
    "pacing.late_rounds",
    "speeds.from_s", "speeds.initial_kmh",
    "energy.traction_work_mj", "energy.air_brake_mj", "energy.electric_brake_mj", "energy.draft_gears_mj",
    "energy.resistance_mj",
    "slide.longest_s",
    "run.exchange_step_ms", "run.wall_s", "run.realtime_factor",
})
METHODS = ("morris", "sobol")


@dataclass(frozen=True)
class Design:
    method: str
    names: tuple[str, ...]                   # parameters as --set writes them
    bounds: tuple[tuple[float, float], ...]
    n: int                                   # Morris: trajectories; Sobol: base samples (a power of 2)
    seed: int
    levels: int = 4

    @property
    def problem(self) -> dict:
        return {"num_vars": len(self.names), "names": list(self.names), "bounds": [list(b) for b in self.bounds]}

    def samples(self) -> np.ndarray:
        if self.method == "morris":
            from SALib.sample import morris
            return morris.sample(self.problem, self.n, num_levels=self.levels, seed=self.seed)
        from SALib.sample import sobol
        return sobol.sample(self.problem, self.n, calc_second_order=False, seed=self.seed)

    def cases(self) -> list[Case]:
        return [Case(i, tuple((k, _fmt(v)) for k, v in zip(self.names, row)))
                for i, row in enumerate(self.samples())]

    def to_json(self) -> dict:
        return {"method": self.method, "names": list(self.names), "bounds": [list(b) for b in self.bounds],
                "n": self.n, "seed": self.seed, "levels": self.levels}


def _fmt(v: float) -> str:
    return repr(float(v))


def output_path(name: str, option: str = "--outputs") -> str:
    """The report path of an output (an alias, or a dotted path of REPORT_SCALARS); ``option``: what the message
    of an unknown one calls it."""
    if name in ALIASES:
        return ALIASES[name]
    if name in REPORT_SCALARS or speeds.is_path(name):
        return name
    if (path := speeds.alias_path(name)) is not None:
        return path
    import difflib
    close = difflib.get_close_matches(name, [*ALIASES, *REPORT_SCALARS], n=3)
    raise SensitivityError(f"{option} {name}: not a report value ({'did you mean ' + ' or '.join(close) + '? ' if close else ''}"
                           f"names: {', '.join(ALIASES)}, time_to_N_kmh, distance_to_N_kmh; or a dotted report path such as "
                           "lead.final_speed_kmh or speeds.kmh_30.after_s)")


def report_value(report: Report | dict, path: str):
    """The number at a dotted path of a report (or of its JSON), None where there is none."""
    v: object = report.to_dict() if isinstance(report, Report) else report
    for part in path.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return None if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) else float(v)


def all_ranges() -> dict[str, tuple[float, float, str]]:
    """What an analysis may vary: every parameter with a plausible range (``params.GROUP.NAME``) and every
    scenario value with one (the operating values the study's cases assume: ``schema.scenario_ranges``)."""
    return {**plausible_ranges(), **scenario_ranges()}


def in_force_values(params: dict[str, dict[str, Any]], scenario_data: dict[str, Any]) -> dict[str, float]:
    """The value in force of everything ``all_ranges`` names: the parameters (``in_force``'s groups) and the
    scenario values with a range (from the scenario as data)."""
    out = {f"params.{g}.{n}": v for g, d in params.items() for n, v in d.items()}
    for key in scenario_ranges():
        v: Any = scenario_data
        for part in key.split("."):
            v = v.get(part, {}) if isinstance(v, dict) else {}
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[key] = float(v)
    return out


def select_parameters(patterns: list[str] | None, in_force: dict[str, float],
                      ranges: dict[str, tuple[float, float, str]] | None = None) -> list[str]:
    """The parameters and scenario values the shell patterns match (default: every parameter with a range;
    scenario values only when named or matched), checked: a pattern that names nothing, or a value without a
    range, or a range that does not hold the value in force, is refused."""
    ranges = all_ranges() if ranges is None else ranges
    known = {f.key for f in all_fields()} | set(scenario_ranges())
    chosen: list[str] = []
    for pat in patterns or ["params.*"]:
        if not any(ch in pat for ch in "*?["):
            if pat not in known and not pat.startswith("params.") and _scenario_key(pat):
                raise SensitivityError(f"--params {pat}: has no range (a scenario value the study's cases do not "
                                       "assume; `heavyhaul check --schema` lists the ones with a plausible range)")
            if pat not in known:
                import difflib
                close = difflib.get_close_matches(pat, sorted(known), n=3)
                raise SensitivityError(f"--params {pat}: no such parameter or scenario value"
                                       + (f" (did you mean {' or '.join(close)}?)" if close else
                                          " (`heavyhaul check --params` lists them)"))
            if pat not in ranges:
                raise SensitivityError(f"--params {pat}: has no range (a sourced value or a numerical setting; "
                                       "`heavyhaul check --params --ranges` lists the ones with a range)")
            hits = [pat]
        else:
            hits = sorted(k for k in ranges if fnmatch.fnmatchcase(k, pat))
            if not hits:
                raise SensitivityError(f"--params {pat}: matches no parameter with a range "
                                       "(`heavyhaul check --params --ranges`)")
        chosen += [h for h in hits if h not in chosen]
    for k in chosen:
        lo, hi, _ = ranges[k]
        v = in_force[k]
        if not lo < hi:
            raise SensitivityError(f"{k}: range {lo:g} .. {hi:g} is empty")
        if not lo <= v <= hi:
            raise SensitivityError(f"{k}: the value in force {v:g} lies outside its range {lo:g} .. {hi:g}")
    return chosen


def _scenario_key(key: str) -> bool:
    """Whether ``key`` is a value of the scenario format (``schema.describe_schema``'s keys)."""
    return any(line.split(":", 1)[0] == key for line in describe_schema().splitlines())


def make_design(method: str, names: list[str], n: int | None, seed: int,
                ranges: dict[str, tuple[float, float, str]] | None = None) -> Design:
    if method not in METHODS:
        raise SensitivityError(f"--method {method}: choose {' or '.join(METHODS)}")
    if len(names) < 2:
        raise SensitivityError(f"{len(names)} parameter chosen: an analysis needs at least two")
    if method == "morris":
        n = 10 if n is None else n
        if n < 2:
            raise SensitivityError(f"--n {n}: Morris needs at least 2 trajectories")
    else:
        n = 64 if n is None else n
        if n < 2 or n & (n - 1):
            raise SensitivityError(f"--n {n}: Sobol needs a power of two of base samples (e.g. 64)")
    ranges = all_ranges() if ranges is None else ranges
    return Design(method, tuple(names), tuple((ranges[k][0], ranges[k][1]) for k in names), n, seed)


def cases_per_design(d: Design) -> int:
    k = len(d.names)
    return d.n * (k + 1) if d.method == "morris" else d.n * (k + 2)


def check_resume(out: Path, design: Design) -> None:
    p = out / "design.json"
    if p.exists():
        old = json.loads(p.read_text())
        if old != design.to_json():
            raise SensitivityError(f"{out}: holds an analysis of another design ({old['method']}, "
                                   f"{len(old['names'])} parameters, n {old['n']}, seed {old['seed']}); "
                                   "give another --out, or the same options to resume it")


def run_analysis(scenario: str, design: Design, outputs: list[str], out: Path, *, base_sets: list[str],
                 jobs: int, scheduler: str | None, echo=print) -> dict:
    """Run (or resume) the design's cases and analyse them: writes every file of the layout, returns the summary."""
    out.mkdir(parents=True, exist_ok=True)
    check_resume(out, design)
    (out / "design.json").write_text(json.dumps(design.to_json(), indent=1))
    cases = design.cases()
    rows = run_sweep(scenario, cases, out, base_sets=base_sets, jobs=jobs, scheduler=scheduler)
    X = np.array([[float(v) for _, v in c.settings] for c in cases])
    reports = [_case_report(out, r) for r in rows]
    Y = {o: np.array([np.nan if rep is None or report_value(rep, output_path(o)) is None
                      else report_value(rep, output_path(o)) for rep in reports]) for o in outputs}
    _write_cases(out / "cases.parquet", design, cases, rows, Y)
    results: list[dict] = []
    summary: dict[str, Any] = {"method": design.method, "cases": len(cases),
                            "failed": sum(1 for r in rows if r["status"] != "completed"), "outputs": {}}
    for o in outputs:
        res, info = analyse(design, X, Y[o])
        results += [{"parameter": p, "output": o, **vals} for p, vals in res.items()]
        summary["outputs"][o] = info
    _write_csv(out / "sensitivity.csv", design.method, results)
    text = format_table(design, summary, results)
    (out / "sensitivity.txt").write_text(text + "\n")
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    write_plots(out / "plots", design, results, outputs)
    return summary


def _case_report(out: Path, row: dict) -> dict | None:
    p = out / "cases" / f"{row['case']}.json"
    return json.loads(p.read_text()) if row.get("status") == "completed" and p.exists() else None


def analyse(design: Design, X: np.ndarray, y: np.ndarray) -> tuple[dict[str, dict], dict]:
    """The indices of one output, and what they rest on. Morris: a trajectory with a failed or undefined case
    (NaN) is left out whole; Sobol needs every case."""
    k = len(design.names)
    ok = np.isfinite(y)
    info: dict[str, Any] = {"cases_used": int(ok.sum()), "cases_lost": int((~ok).sum())}
    if ok.any():
        q = np.percentile(y[ok], [5, 50, 95])
        info.update(p5=float(q[0]), p50=float(q[1]), p95=float(q[2]))
    nan: dict[str, dict] = {p: {} for p in design.names}
    if design.method == "morris":
        from SALib.analyze import morris
        traj = np.isfinite(y.reshape(-1, k + 1)).all(axis=1)
        info["trajectories_used"] = int(traj.sum())
        if traj.sum() < 2:
            info["note"] = "fewer than two complete trajectories: no indices"
            return {p: {"mu_star": None, "mu_star_conf": None, "sigma": None, "mu": None} for p in nan}, info
        keep = np.repeat(traj, k + 1)
        if np.ptp(y[keep]) == 0.0:       # a constant output: every effect is zero (SALib would divide by zero)
            res = {p: {"mu_star": 0.0, "mu_star_conf": 0.0, "sigma": 0.0, "mu": 0.0} for p in design.names}
        else:
            si = morris.analyze(design.problem, X[keep], y[keep], num_levels=design.levels, seed=design.seed)
            res = {p: {"mu_star": float(si["mu_star"][i]), "mu_star_conf": float(si["mu_star_conf"][i]),
                       "sigma": float(si["sigma"][i]), "mu": float(si["mu"][i])} for i, p in enumerate(design.names)}
        rank = sorted(design.names, key=lambda p: -(res[p]["mu_star"] or 0.0))
    else:
        from SALib.analyze import sobol
        if not ok.all():
            info["note"] = "Sobol needs every case: no indices"
            return {p: {"S1": None, "S1_conf": None, "ST": None, "ST_conf": None} for p in nan}, info
        if np.ptp(y) == 0.0:
            res = {p: {"S1": 0.0, "S1_conf": 0.0, "ST": 0.0, "ST_conf": 0.0} for p in design.names}
        else:
            si = sobol.analyze(design.problem, y, calc_second_order=False, seed=design.seed)
            res = {p: {"S1": float(si["S1"][i]), "S1_conf": float(si["S1_conf"][i]), "ST": float(si["ST"][i]),
                       "ST_conf": float(si["ST_conf"][i])} for i, p in enumerate(design.names)}
        rank = sorted(design.names, key=lambda p: -(res[p]["ST"] or 0.0))
    info["ranking"] = rank
    return res, info


def _write_cases(path: Path, design: Design, cases: list[Case], rows: list[dict], Y: dict[str, np.ndarray]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    cols = {"case": pa.array([c.name for c in cases]), "status": pa.array([r["status"] for r in rows]),
            "error": pa.array([r.get("error", "") or "" for r in rows])}
    for i, k in enumerate(design.names):
        cols[k] = pa.array([float(c.settings[i][1]) for c in cases], type=pa.float64())
    for o, y in Y.items():
        cols[o] = pa.array([None if not np.isfinite(v) else float(v) for v in y], type=pa.float64())
    pq.write_table(pa.table(cols), path)


def _write_csv(path: Path, method: str, results: list[dict]) -> None:
    import csv
    keys = ["parameter", "output"] + (["mu_star", "mu_star_conf", "sigma", "mu"] if method == "morris"
                                      else ["S1", "S1_conf", "ST", "ST_conf"])
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in results:
            w.writerow({k: "" if r.get(k) is None else r[k] for k in keys})


def _g(x, spec=".4g") -> str:
    return "-" if x is None else format(x, spec)


def format_table(design: Design, summary: dict, results: list[dict]) -> str:
    measure = "mu_star" if design.method == "morris" else "ST"
    lines = [f"{design.method} over {len(design.names)} parameters, {summary['cases']} cases "
             f"({summary['failed']} failed)"]
    for o, info in summary["outputs"].items():
        lines.append("")
        spread = (f"5 % {_g(info.get('p5'))}, median {_g(info.get('p50'))}, 95 % {_g(info.get('p95'))}"
                  if "p5" in info else "no value")
        lines.append(f"{o}: over the design's {info['cases_used']} cases {spread}"
                     + (f"; {info['cases_lost']} lost" if info["cases_lost"] else "")
                     + (f" ({info['note']})" if info.get("note") else ""))
        rows = sorted((r for r in results if r["output"] == o), key=lambda r: -(r.get(measure) or 0.0))
        if design.method == "morris":
            lines.append(f"  {'parameter':<46} {'mu*':>11} {'+-':>10} {'sigma':>11}")
            lines += [f"  {r['parameter']:<46} {_g(r['mu_star']):>11} {_g(r['mu_star_conf']):>10} "
                      f"{_g(r['sigma']):>11}" for r in rows]
        else:
            lines.append(f"  {'parameter':<46} {'S1':>8} {'+-':>8} {'ST':>8} {'+-':>8}")
            lines += [f"  {r['parameter']:<46} {_g(r['S1'], '.3f'):>8} {_g(r['S1_conf'], '.3f'):>8} "
                      f"{_g(r['ST'], '.3f'):>8} {_g(r['ST_conf'], '.3f'):>8}" for r in rows]
    return "\n".join(lines)


def write_plots(out: Path, design: Design, results: list[dict], outputs: list[str]) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    paths = []
    measure, conf = ("mu_star", "mu_star_conf") if design.method == "morris" else ("ST", "ST_conf")
    for o in outputs:
        rows = [r for r in results if r["output"] == o and r.get(measure) is not None]
        if not rows:
            continue
        rows.sort(key=lambda r: r[measure])
        fig, ax = plt.subplots(figsize=(8, 0.35 * len(rows) + 1.5))
        ax.barh([r["parameter"].removeprefix("params.") for r in rows], [r[measure] for r in rows],
                xerr=[r[conf] or 0.0 for r in rows], color="#4477aa")
        ax.set_xlabel(f"{'mu* (mean absolute elementary effect)' if measure == 'mu_star' else 'total Sobol index'} "
                      f"of {o}")
        ax.set_title(f"{o}: the parameters ranked")
        ax.grid(True, axis="x", alpha=0.3)
        fig.tight_layout()
        p = out / f"{o}_tornado.png"
        fig.savefig(p, dpi=100)
        plt.close(fig)
        paths.append(p)
        if design.method == "morris":
            fig, ax = plt.subplots(figsize=(7, 5))
            ax.scatter([r["mu_star"] for r in rows], [r["sigma"] for r in rows])
            for r in rows[-8:]:
                ax.annotate(r["parameter"].removeprefix("params."), (r["mu_star"], r["sigma"]), fontsize=7)
            ax.set_xlabel("mu*")
            ax.set_ylabel("sigma (interaction, non-linearity)")
            ax.set_title(f"{o}: Morris screening")
            ax.grid(True, alpha=0.3)
            fig.tight_layout()
            p = out / f"{o}_mu_sigma.png"
            fig.savefig(p, dpi=100)
            plt.close(fig)
            paths.append(p)
    return paths

