"""The run report (docs/report_format.md), computed from the bag alone: ``Report``, written as JSON from it.
Its printed tables are ``report_tables``, its plots ``report_plots``."""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from ros_heavyhaul.bag.read import RunData, read_run
from ros_heavyhaul.analysis.holding import uncommanded_releases
from ros_heavyhaul.analysis.json_numbers import json_number as _num
from ros_heavyhaul.analysis.speeds import STOPPED_KMH, speeds_section
from ros_heavyhaul.bag.runmeta import RunMeta
from ros_heavyhaul.physics.commands import Handle
from ros_heavyhaul.scenario.params import differences


def _times_from(ns: np.ndarray, origin_ns: int | None) -> list:
    if origin_ns is None:
        return [None] * len(ns)
    return [None if v < 0 else _num((int(v) - origin_ns) * 1e-9) for v in ns]


def command_times(data: RunData) -> tuple[int | None, int | None]:
    app = rel = None
    for t_ns, handle, _ in data.commands:
        if app is None and handle in (Handle.SERVICE, Handle.EMERGENCY):
            app = t_ns
        elif app is not None and rel is None and handle == Handle.RELEASE:
            rel = t_ns
    return app, rel


def brake_section(data: RunData) -> dict:
    meta = data.meta
    app, rel = command_times(data)
    out: dict[str, Any] = {"threshold_kpa": meta.threshold_kpa, "application_command_s": _num(app * 1e-9) if app is not None else None,
           "release_command_s": _num(rel * 1e-9) if rel is not None else None,
           "retracted_kpa": meta.retracted_kpa,
           "wagon_brake_start_s": [], "wagon_release_start_s": [], "wagon_release_retracted_s": [],
           "wagon_bc_final_kpa": [],
           "wagon_bc_max_kpa": [], "wagon_bp_final_kpa": [],
           "latest_brake_start": {"wagon": None, "t_s": None}, "latest_release_start": {"wagon": None, "t_s": None},
           "latest_release_retracted": {"wagon": None, "t_s": None},
           "mean_bc_final_kpa": None, "uncommanded_releases": []}
    if not data.brake_last:
        return out
    cat = lambda attr: np.concatenate([np.asarray(getattr(m, attr)) for m in data.brake_last])  # noqa: E731
    out["wagon_brake_start_s"] = _times_from(cat("brake_start_ns"), app)
    out["wagon_release_start_s"] = _times_from(cat("release_start_ns"), rel)
    if hasattr(data.brake_last[0], "retracted_ns"):
        out["wagon_release_retracted_s"] = _times_from(cat("retracted_ns"), rel)
    out["wagon_bc_final_kpa"] = [_num(v / 1e3) for v in cat("brake_cylinder_pa")]
    out["wagon_bc_max_kpa"] = [_num(v / 1e3) for v in cat("brake_cylinder_max_pa")]
    out["wagon_bp_final_kpa"] = [_num(v / 1e3) for v in cat("brake_pipe_pa")]
    for key, times in (("latest_brake_start", out["wagon_brake_start_s"]),
                       ("latest_release_start", out["wagon_release_start_s"]),
                       ("latest_release_retracted", out["wagon_release_retracted_s"])):
        started = [(t, w) for w, t in enumerate(times, start=1) if t is not None]
        if started:
            t, w = max(started)
            out[key] = {"wagon": w, "t_s": t}
    bcs = [v for v in out["wagon_bc_final_kpa"] if v is not None]
    out["mean_bc_final_kpa"] = _num(np.mean(bcs)) if bcs else None
    out["uncommanded_releases"] = [e.to_dict() for e in uncommanded_releases(data.brake_t_ns, data.bc_pa, data.commands)]
    out.update(reservoir_section(data))
    return out


def reservoir_section(data: RunData) -> dict:
    """Per wagon the lowest auxiliary reservoir pressure over the recorded samples (at the recording rate of
    the brake states), and the lowest of the train with its wagon and time."""
    if not data.ar_pa.size:
        return {"wagon_ar_min_kpa": [], "lowest_ar": {"wagon": None, "kpa": None, "t_s": None}}
    low = data.ar_pa.min(axis=0)
    w = int(np.argmin(low))
    k = int(np.argmin(data.ar_pa[:, w]))
    return {"wagon_ar_min_kpa": [_num(v / 1e3) for v in low],
            "lowest_ar": {"wagon": w + 1, "kpa": _num(low[w] / 1e3), "t_s": _num(data.brake_t_ns[k] * 1e-9)}}


def coupler_section(data: RunData) -> dict:
    m = data.train_last
    empty = {"kn": None, "coupler": None, "t_s": None}
    out: dict[str, Any]
    if m is None or len(m.max_tension_n) == 0:
        out = {"max_tension_kn": [], "max_compression_kn": [], "largest_tension": dict(empty),
               "largest_compression": dict(empty), "mean_max_tension_kn": None, "mean_max_compression_kn": None,
               "limit_kn": None, "couplers_over_limit": [], "exceedances": None}
    else:
        mt, mc = np.asarray(m.max_tension_n), np.asarray(m.max_compression_n)
        it, ic = int(np.argmax(mt)), int(np.argmax(mc))
        tt, tc = np.asarray(m.max_tension_t_ns), np.asarray(m.max_compression_t_ns)
        out = {
            "max_tension_kn": [_num(v / 1e3) for v in mt],
            "max_compression_kn": [_num(v / 1e3) for v in mc],
            "largest_tension": {"kn": _num(mt[it] / 1e3), "coupler": it + 1,
                                "t_s": _num(tt[it] * 1e-9) if tt[it] >= 0 else None},
            "largest_compression": {"kn": _num(mc[ic] / 1e3), "coupler": ic + 1,
                                    "t_s": _num(tc[ic] * 1e-9) if tc[ic] >= 0 else None},
            "mean_max_tension_kn": _num(mt.mean() / 1e3),
            "mean_max_compression_kn": _num(mc.mean() / 1e3),
            **strength_section(data, mt, mc),
        }
    out.update(safety_sections(data, out))
    return out


def safety_sections(data: RunData, couplers: dict) -> dict:
    """What a safety engineer asks next (docs/report_format.md): the force budget of both extremes with their
    phase (``analysis/budget.py``, ``phases.py``), the operating limits passed (``limits.py``) and the fatigue
    (``fatigue.py``); the extremes' dicts in ``couplers`` gain their budget's keys."""
    from ros_heavyhaul.analysis.budget import budget_section
    from ros_heavyhaul.analysis.fatigue import fatigue_section
    from ros_heavyhaul.analysis.limits import limits_section
    from ros_heavyhaul.analysis.phases import phases
    from ros_heavyhaul.scenario.schema import scenario_ranges

    ph = phases(data)
    b = budget_section(data, ph, {k: couplers[k] for k in ("largest_tension", "largest_compression")})
    for key, parts in b["parts"].items():
        couplers[key].update({k: _num(v) if isinstance(v, float) else v for k, v in parts.items()})
    exponent = float(data.meta.scenario_data.get("analysis", {}).get("sn_exponent", 4.0))
    lo, hi, _ = scenario_ranges()["analysis.sn_exponent"]
    return {"budget": b["budget"], "limits": limits_section(data, ph),
            "fatigue": fatigue_section(data, exponent, (lo, hi))}


def strength_section(data: RunData, mt: np.ndarray, mc: np.ndarray) -> dict:
    """Couplers against their strength limit (the vehicle types' coupler_limit_n): which couplers' extremes
    (every integration step) went past it, and how many times the recorded force series crossed it upwards."""
    limits = data.meta.coupler_limit_n
    if not limits or all(v is None for v in limits):
        return {"limit_kn": None, "couplers_over_limit": [], "exceedances": None}
    lim = np.array([np.inf if v is None else v for v in limits])
    over = [i + 1 for i in range(lim.size) if mt[i] > lim[i] or mc[i] > lim[i]]
    events = 0
    if data.coupler_force_n.size:
        above = np.abs(data.coupler_force_n) > lim[None, :]
        events = int(above[0].sum() + (above[1:] & ~above[:-1]).sum())
    given = sorted({v for v in limits if v is not None})
    return {"limit_kn": [_num(v / 1e3) for v in given], "couplers_over_limit": over, "exceedances": events}


def lead_section(data: RunData) -> dict:
    if data.train_t_ns.size == 0:
        return {"max_speed_kmh": None, "avg_speed_kmh": None, "final_speed_kmh": None, "distance_m": None,
                "min_speed_kmh": None}
    t = data.train_t_ns * 1e-9
    x = data.position_m[:, 0]
    v = data.speed_m_s[:, 0]
    rng = data.meta.scenario_data["evaluation"]
    sel = (x >= rng["from_m"]) & (x <= rng["to_m"])
    if not sel.any():
        return {"max_speed_kmh": None, "avg_speed_kmh": None, "final_speed_kmh": _num(v[-1] * 3.6),
                "distance_m": _num(x[-1] - x[0]), "min_speed_kmh": None}
    ts, xs = t[sel], x[sel]
    dur = ts[-1] - ts[0]
    return {"max_speed_kmh": _num(v[sel].max() * 3.6),
            "avg_speed_kmh": _num((xs[-1] - xs[0]) / dur * 3.6) if dur > 0 else None,
            "final_speed_kmh": _num(v[-1] * 3.6), "distance_m": _num(x[-1] - x[0]),
            "min_speed_kmh": _num(v[sel].min() * 3.6)}         # at the recorded samples, as the maximum


def energy_section(data: RunData) -> dict:
    """Cumulative energies of the run [MJ] from the last train state: traction work, and what the air brakes,
    the electric brakes, the draft gears (work into the connections) and the running resistance took."""
    m = data.train_last
    keys = (("traction_work_mj", "work_traction_j"), ("air_brake_mj", "dissipated_air_brake_j"),
            ("electric_brake_mj", "dissipated_electric_brake_j"), ("draft_gears_mj", "dissipated_draft_gear_j"),
            ("resistance_mj", "dissipated_resistance_j"))
    return {k: (_num(getattr(m, f) / 1e6) if m is not None and hasattr(m, f) else None) for k, f in keys}


def slide_section(data: RunData) -> dict:
    """Wheel slide: the vehicles whose brake demanded more than the adhesion (params.adhesion) at some point, with
    how long (wagons numbered 1..N from the front, locomotives by vehicle number). Older bags: not recorded."""
    m = data.train_last
    t = np.asarray(getattr(m, "slide_time_s", []) if m is not None else [])
    if t.size == 0:
        return {"recorded": False, "wagons": [], "locomotives": [], "longest_s": None}
    kinds = data.meta.vehicle_kinds
    wagon_no = {v: j + 1 for j, v in enumerate(i for i, k in enumerate(kinds) if k == "wagon")}
    slid = [i for i in range(t.size) if t[i] > 0.0]
    return {"recorded": True,
            "wagons": [{"wagon": wagon_no[i], "s": _num(t[i])} for i in slid if kinds[i] == "wagon"],
            "locomotives": [{"vehicle": i + 1, "s": _num(t[i])} for i in slid if kinds[i] != "wagon"],
            "longest_s": _num(t.max()) if slid else None}




def stop_section(data: RunData) -> dict:
    """When the train stops: the lead's first fall below STOPPED_KMH after the brake application (after the start
    without one), time and distance from the application command (linear between recorded samples)."""
    out = {"stopped": False, "from_s": None, "time_s": None, "distance_m": None}
    if not data.train_t_ns.size:
        return out
    app, _ = command_times(data)
    t = data.train_t_ns * 1e-9
    v, x = data.speed_m_s[:, 0], data.position_m[:, 0]
    t0 = app * 1e-9 if app is not None else 0.0
    out["from_s"] = _num(t0)
    after = np.nonzero((t >= t0) & (v < STOPPED_KMH / 3.6))[0]
    if not after.size or after[0] == 0 or v[after[0] - 1] < STOPPED_KMH / 3.6:
        return out
    k = after[0]
    f = (v[k - 1] - STOPPED_KMH / 3.6) / (v[k - 1] - v[k])
    t_stop = t[k - 1] + f * (t[k] - t[k - 1])
    x_stop = x[k - 1] + f * (x[k] - x[k - 1])
    x0 = float(np.interp(t0, t, x))
    out.update(stopped=True, time_s=_num(t_stop - t0), distance_m=_num(x_stop - x0))
    return out


def pacing_section(data: RunData) -> dict:
    """How a paced run (schedule.rate > 0) kept to the wall clock, from its recorded windows (``/lockstep/pace``):
    the lag of every round behind its due time (a window's rounds share its lag), its median, 99th percentile and
    largest, and how many rounds were late (the run could not keep up). The first round, which sets the origin,
    is not counted."""
    rate = float((data.meta.scenario_data.get("schedule") or {}).get("rate", 0.0) or 0.0)
    out: dict[str, Any] = {"rate": rate, "rounds": 0, "lag_p50_ms": None, "lag_p99_ms": None, "lag_max_ms": None,
                           "late_rounds": None}
    if not data.pace:
        return out
    rounds = np.array([p[1] for p in data.pace])
    lags_ms = np.repeat(np.array([p[2] for p in data.pace]) * 1e3, rounds)
    out.update(rounds=int(rounds.sum()), lag_p50_ms=_num(np.percentile(lags_ms, 50)),
               lag_p99_ms=_num(np.percentile(lags_ms, 99)), lag_max_ms=_num(lags_ms.max()),
               late_rounds=int(sum(p[1] for p in data.pace if p[3])))
    return out


def provenance_section(meta: RunMeta) -> dict:
    """What produced the run: the code (version, commit, dirty tree) and every parameter that differs from
    today's defaults (``params.group.name``, default, value). Bags from before provenance have neither."""
    values = meta.params
    return {"code": meta.code, "scenario_file": meta.scenario_file,
            "params_recorded": values is not None,
            "params_changed": [{"key": k, "default": d, "value": v} for k, d, v in differences(values or {})]}


@dataclass(frozen=True)
class Report:
    """The run report (docs/report_format.md): what ``heavyhaul report`` prints and writes as JSON
    (``to_dict``). The sections are the JSON's objects; vehicle numbering: vehicle 1 = lead locomotive, coupler n
    at the rear of vehicle n, wagons 1..N counted separately."""

    scenario: str
    sim_time_s: float | None
    vehicles: int
    vehicle_kinds: list[str]
    wagons: int
    brake: dict[str, Any]
    couplers: dict[str, Any]
    lead: dict[str, Any]
    stop: dict[str, Any]
    energy: dict[str, Any]
    slide: dict[str, Any]
    provenance: dict[str, Any]
    run: dict[str, Any]
    pacing: dict[str, Any] | None = None
    speeds: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def to_json(self, indent: int | None = 1) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Report:
        """From the JSON ``to_dict`` wrote (``heavyhaul report --json``); a key it lacks is None."""
        values: dict[str, Any] = {f.name: data.get(f.name) for f in fields(cls)}
        return cls(**values)


def build_report(data: RunData) -> Report:
    meta = data.meta
    sim_s = meta.completed_rounds * meta.dt_ns * 1e-9
    if meta.truncated:          # a damaged bag: the time the read part reaches, every state complete
        ends = [a[-1] for a in (data.brake_t_ns, data.train_t_ns) if a.size]
        sim_s = min(ends) * 1e-9 if ends else 0.0
    return Report(**{
        "scenario": meta.scenario,
        "sim_time_s": _num(sim_s),
        "vehicles": meta.vehicles,
        "vehicle_kinds": meta.vehicle_kinds,
        "wagons": meta.wagons,
        "brake": brake_section(data),
        "couplers": coupler_section(data),
        "lead": lead_section(data),
        "stop": stop_section(data),
        "energy": energy_section(data),
        "slide": slide_section(data),
        "provenance": provenance_section(meta),
        "pacing": pacing_section(data),
        "speeds": speeds_section(data, command_times(data)[0]),
        "run": {"mode": meta.mode, "nodes": meta.nodes, "exchange_step_ms": meta.exchange_step_ms,
                "wall_s": _num(meta.wall_s), "realtime_factor": _num(meta.realtime_factor),
                "status": meta.status, "submodels": meta.submodels,
                "missing": meta.truncated},
    })


def report_bag(path: str | Path) -> Report:
    return build_report(read_run(path))
