"""The time and distance the lead takes to reach a speed (the report's ``speeds`` section, docs/report_format.md).

From the application command (the run's start without one), as the ``stop`` section counts: for every whole
km/h between the lead's speed then and the lowest or highest it reaches afterwards, the first time it reaches that
speed, falling to it from above when it was faster at the origin, rising to it when it was slower; linear between
recorded samples (as ``stop``). 0 km/h is reached when the lead falls below ``STOPPED_KMH``, where ``stop``
counts the train stopped (a train held by its brakes creeps on at a few mm/s in the model). The keys are ``kmh_N`` (a name, so that an objective can read
``speeds.kmh_30.after_s``); ``time_to_30_kmh`` and ``distance_to_30_kmh`` are the outputs' short names
(``sensitivity.output_path``). A speed the lead never reaches is absent: as an output it has no value."""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

import numpy as np

from ros_heavyhaul.analysis.json_numbers import json_number as num

if TYPE_CHECKING:
    from ros_heavyhaul.bag.read import RunData

STOPPED_KMH = 0.1      # [A] the lead counts as stopped below this speed (the brakes fade to rest below 0.18 km/h)
# a report path into this section, and the short names for its after_s and distance_m
PATH = re.compile(r"speeds\.kmh_(\d{1,3})\.(t_s|after_s|distance_m)")
ALIAS = re.compile(r"(time|distance)_to_(\d{1,3})_kmh")


def alias_path(name: str) -> str | None:
    """``time_to_N_kmh`` -> ``speeds.kmh_N.after_s``, ``distance_to_N_kmh`` -> ``speeds.kmh_N.distance_m``."""
    m = ALIAS.fullmatch(name)
    if m is None:
        return None
    return f"speeds.kmh_{int(m.group(2))}.{'after_s' if m.group(1) == 'time' else 'distance_m'}"


def is_path(name: str) -> bool:
    m = PATH.fullmatch(name)
    return m is not None and m.group(1) == str(int(m.group(1)))        # kmh_30, not kmh_030


def speeds_section(data: RunData, app_ns: int | None) -> dict:
    """``from_s`` (the origin: ``app_ns``, the application command, or the first sample without one),
    ``initial_kmh`` (the lead's speed there) and per whole km/h reached ``kmh_N``: ``t_s`` (simulation time),
    ``after_s`` and ``distance_m`` (from the origin)."""
    out: dict = {"from_s": None, "initial_kmh": None}
    if data.train_t_ns.size < 2:
        return out
    t = data.train_t_ns * 1e-9
    v_kmh = data.speed_m_s[:, 0] * 3.6
    x = data.position_m[:, 0]
    t0 = app_ns * 1e-9 if app_ns is not None else float(t[0])
    if t0 > t[-1]:
        return out
    t0 = max(t0, float(t[0]))
    v0 = float(np.interp(t0, t, v_kmh))
    x0 = float(np.interp(t0, t, x))
    out.update(from_s=num(t0), initial_kmh=num(v0))
    k0 = int(np.searchsorted(t, t0, side="right"))      # the first sample after the origin
    # the path from the origin: the origin itself, then the recorded samples after it
    ts = np.concatenate([[t0], t[k0:]])
    vs = np.concatenate([[v0], v_kmh[k0:]])
    xs = np.concatenate([[x0], x[k0:]])
    lo, hi = float(vs.min()), float(vs.max())
    for n in range(0 if lo < STOPPED_KMH else max(1, math.ceil(lo)), math.floor(hi) + 1):
        target = STOPPED_KMH if n == 0 else float(n)
        hit = _first_reach(ts, vs, xs, target, falling=n < v0)
        if hit is not None:
            out[f"kmh_{n}"] = {"t_s": num(hit[0]), "after_s": num(hit[0] - t0), "distance_m": num(hit[1] - x0)}
    return out


def _first_reach(ts: np.ndarray, vs: np.ndarray, xs: np.ndarray, target: float,
                 falling: bool) -> tuple[float, float] | None:
    """(time, position) where ``vs`` first reaches ``target`` from the side it starts on, linear between samples."""
    reached = vs <= target if falling else vs >= target
    idx = np.nonzero(reached)[0]
    if not idx.size:
        return None
    k = int(idx[0])
    if k == 0:
        return float(ts[0]), float(xs[0])
    f = (vs[k - 1] - target) / (vs[k - 1] - vs[k])
    return float(ts[k - 1] + f * (ts[k] - ts[k - 1])), float(xs[k - 1] + f * (xs[k] - xs[k - 1]))
