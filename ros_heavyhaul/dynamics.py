"""Longitudinal train dynamics: every vehicle a mass on the track, coupled through ``draft_gear.Connections``.

    m_i a_i = T_i - B_i - R_i - G_i + F_{i-1} - F_i

with T traction (+) or electric brake (-), B the air brake, R the running resistance (basic + curve),
G the grade force, F_n the force of coupler n (tension positive; coupler n = rear of vehicle n). Positions
are the vehicles' fronts along the line, forward positive. Integration: semi-implicit (symplectic) Euler
at a fixed step, hysteresis states committed once per step; per-coupler extremes taken at every step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .draft_gear import Connections
from .parameters import GRAVITY_M_S2
from .track import Track

_V_EPS_M_S = 0.05      # [A] speed below which resistances fade linearly (no motion caused by friction)


@dataclass(frozen=True)
class DavisResistance:
    """Basic resistance per vehicle, F = (a + b v + c v^2) [N/kN] * weight [kN], v in km/h."""

    a_n_kn: np.ndarray
    b_n_kn_kmh: np.ndarray
    c_n_kn_kmh2: np.ndarray
    curve_n_kn_m: float = 600.0      # curve resistance w_r = curve / R [N/kN] (TB/T 1407: 600/R)

    def basic_n(self, speed_m_s, weight_n):
        v = np.abs(speed_m_s) * 3.6
        return (self.a_n_kn + self.b_n_kn_kmh * v + self.c_n_kn_kmh2 * v * v) * weight_n / 1000.0


@dataclass(frozen=True)
class TractionLaw:
    """Locomotive force against speed and demand: traction d*min(F_max, P/v), electric brake
    d*min(F_eb, P_eb/v) fading linearly to zero below fade_speed."""

    max_traction_n: float
    traction_power_w: float
    max_brake_n: float
    brake_power_w: float
    brake_fade_m_s: float = 5.0 / 3.6      # [A]

    def force_n(self, speed_m_s, traction_demand, brake_demand):
        v = np.maximum(np.abs(speed_m_s), 0.1)
        trac = traction_demand * np.minimum(self.max_traction_n, self.traction_power_w / v)
        eb = brake_demand * np.minimum(self.max_brake_n, self.brake_power_w / v)
        eb = eb * np.clip(np.abs(speed_m_s) / self.brake_fade_m_s, 0.0, 1.0)
        return trac - eb * np.sign(speed_m_s)


@dataclass(frozen=True)
class AirBrakeLaw:
    """Retarding force of a wagon from its cylinder: (p A - F_spring) * ratio * efficiency * mu(v),
    mu = k (v + a) / (b v + a), v in km/h."""

    cylinder_area_m2: float
    spring_at_stroke_n: float
    rigging_ratio: float
    efficiency: float
    mu_k: float
    mu_a: float
    mu_b: float

    def force_n(self, bc_gauge_pa, speed_m_s):
        shoe = np.maximum(bc_gauge_pa * self.cylinder_area_m2 - self.spring_at_stroke_n, 0.0) \
            * self.rigging_ratio * self.efficiency
        v = np.abs(speed_m_s) * 3.6
        mu = self.mu_k * (v + self.mu_a) / (self.mu_b * v + self.mu_a)
        return shoe * mu


@dataclass
class TrainOutput:
    step: int
    position_m: np.ndarray
    speed_m_s: np.ndarray
    coupler_force_n: np.ndarray
    coupler_deflection_m: np.ndarray
    max_tension_n: np.ndarray
    max_compression_n: np.ndarray
    max_tension_t_ns: np.ndarray
    max_compression_t_ns: np.ndarray
    brake_force_n: np.ndarray
    traction_force_n: np.ndarray
    work_traction_j: float
    dissipated_resistance_j: float
    dissipated_draft_gear_j: float


class TrainDynamics:
    def __init__(self, mass_kg: np.ndarray, length_m: np.ndarray, connections: Connections, track: Track,
                 resistance: DavisResistance, *, front_position_m: float, speed_m_s: float,
                 loco_index: list[int], traction: TractionLaw, brake_law: AirBrakeLaw | None,
                 wagon_index: list[int]):
        self.m = np.asarray(mass_kg, dtype=float)
        self.length = np.asarray(length_m, dtype=float)
        self.n = self.m.size
        self.conn = connections
        self.track = track
        self.res = resistance
        self.weight_n = self.m * GRAVITY_M_S2
        self.x = front_position_m - np.concatenate(([0.0], np.cumsum(self.length[:-1])))
        self.v = np.full(self.n, float(speed_m_s))
        self.loco_index = np.array(loco_index, dtype=int)
        self.wagon_index = np.array(wagon_index, dtype=int)
        self.traction = traction
        self.brake_law = brake_law
        self.trac_demand = np.zeros(len(loco_index))
        self.eb_demand = np.zeros(len(loco_index))
        self.bc_gauge_pa = np.zeros(len(wagon_index))
        nc = self.n - 1
        self.max_t = np.zeros(nc)
        self.max_c = np.zeros(nc)
        self.max_t_ns = np.full(nc, -1, dtype=np.int64)
        self.max_c_ns = np.full(nc, -1, dtype=np.int64)
        self.f_coupler = np.zeros(nc)
        self.f_brake = np.zeros(self.n)
        self.f_trac = np.zeros(self.n)
        self.work_traction_j = 0.0
        self.dissipated_resistance_j = 0.0
        self.work_draft_gear_j = 0.0

    def deflection_m(self, x=None) -> np.ndarray:
        x = self.x if x is None else x
        return (x[:-1] - self.length[:-1]) - x[1:]

    def set_inputs(self, bc_gauge_pa: np.ndarray | None, traction_demand, brake_demand) -> None:
        if bc_gauge_pa is not None:
            self.bc_gauge_pa = np.asarray(bc_gauge_pa, dtype=float)
        self.trac_demand = np.asarray(traction_demand, dtype=float)
        self.eb_demand = np.asarray(brake_demand, dtype=float)

    def _accel(self, x, v, commit: bool):
        e = self.deflection_m(x)
        e_dot = v[:-1] - v[1:]
        f = self.conn.force(e, e_dot, commit)
        fade = np.clip(v / _V_EPS_M_S, -1.0, 1.0)
        centre = x - 0.5 * self.length
        grade = self.track.grade_at(centre)
        f_grade = self.weight_n * np.sin(np.arctan(grade / 100.0))
        curv = self.track.curvature_at(centre)
        f_res = (self.res.basic_n(v, self.weight_n) + self.res.curve_n_kn_m * curv * self.weight_n / 1000.0) * fade
        f_trac = np.zeros(self.n)
        f_trac[self.loco_index] = self.traction.force_n(v[self.loco_index], self.trac_demand, self.eb_demand)
        f_brake = np.zeros(self.n)
        if self.brake_law is not None and self.wagon_index.size:
            f_brake[self.wagon_index] = self.brake_law.force_n(self.bc_gauge_pa, v[self.wagon_index]) * fade[self.wagon_index]
        net = f_trac - f_brake - f_res - f_grade
        net[1:] += f
        net[:-1] -= f
        if commit:
            self.f_coupler, self.f_brake, self.f_trac = f, f_brake, f_trac
            self._f_res = f_res
        return net / self.m, f, e_dot, f_res, f_brake, f_trac

    def advance_round(self, step: int, t_ns: int, dt_ns: int, n_substeps: int) -> TrainOutput:
        dt_sub_ns = dt_ns // n_substeps
        dt = dt_sub_ns * 1e-9
        for sub in range(n_substeps):
            a, f, e_dot, f_res, f_brake, f_trac = self._accel(self.x, self.v, commit=True)
            self.v = self.v + a * dt
            self.x = self.x + self.v * dt
            self.work_traction_j += float(np.dot(f_trac, self.v)) * dt
            self.dissipated_resistance_j += float(np.dot(f_res + f_brake, self.v)) * dt
            self.work_draft_gear_j += float(np.dot(f, self.v[:-1] - self.v[1:])) * dt
            t_end = t_ns + (sub + 1) * dt_sub_ns
            tension = np.maximum(f, 0.0)
            comp = np.maximum(-f, 0.0)
            new_t = tension > self.max_t
            new_c = comp > self.max_c
            self.max_t = np.where(new_t, tension, self.max_t)
            self.max_c = np.where(new_c, comp, self.max_c)
            self.max_t_ns[new_t] = t_end
            self.max_c_ns[new_c] = t_end
        return self.output(step)

    def output(self, step: int) -> TrainOutput:
        return TrainOutput(
            step=step, position_m=self.x.copy(), speed_m_s=self.v.copy(), coupler_force_n=self.f_coupler.copy(),
            coupler_deflection_m=self.deflection_m(), max_tension_n=self.max_t.copy(),
            max_compression_n=self.max_c.copy(), max_tension_t_ns=self.max_t_ns.copy(),
            max_compression_t_ns=self.max_c_ns.copy(), brake_force_n=self.f_brake.copy(),
            traction_force_n=self.f_trac.copy(), work_traction_j=self.work_traction_j,
            dissipated_resistance_j=self.dissipated_resistance_j,
            dissipated_draft_gear_j=self.work_draft_gear_j)
