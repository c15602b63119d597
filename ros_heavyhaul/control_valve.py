"""120-1 control valves of a block of wagons (vectorised), with their reservoirs and brake cylinders.

Model (first version; see README "Brake model"):

- Main piston (carrying the graduating valve) and slide valve, coupled by a lost motion: the piston,
  driven by (p_AR - p_BP) A_p against the stabilizing spring (x > 0) or the deceleration spring (x < 0),
  moves alone against its own friction inside the lost motion and drags the slide valve (both frictions)
  at either end of it. The service passage needs the slide valve in service position and the graduating
  valve open (piston ahead of the slide valve): a piston that falls back by the lost motion closes it and
  laps the valve, and releasing needs the larger force that moves the slide valve back. Viscous and
  quadratic damping; the piston mass (0.9 kg) gives m/c = 0.4 ms, far below the step, so the inertial
  term is dropped (quasi-steady velocity).
- Ports follow the slide valve and open over ``port_ramp_m`` of travel: release (charging BP->AR, BP->ARR, BC exhaust), quick
  service I (BP -> QS chamber, which vents through a small hole), quick service II (BP -> BC until the
  BC reaches the local-reduction cut-off), service (AR -> BC), accelerated release (ARR -> BP while the
  BC still holds air).
- Emergency valve: an emergency chamber follows BP through a choke; a fall fast enough to open the trip
  differential latches the valve: BP vented locally, BC filled fast to the stage pressure, then slowly.
- Brake cylinder: a piston against release spring preload + stiffness with Coulomb friction (quasi-static
  stroke within the friction band), so its volume grows with pressure up to full stroke.
- Every chamber carries mass and internal energy; orifice flows are compressible (``gas.py``).
"""

from __future__ import annotations

import numpy as np

from .gas import Chambers, orifice_mass_flow
from .parameters import (
    AMBIENT_K,
    ATMOSPHERE_ABS_PA,
    CP_AIR_J_KGK,
    ControlValveParams,
    OrificeParams,
    area_of,
)


def _ramp(x, x0, width):
    """0 below x0, 1 above x0 + width, linear in between."""
    return np.clip((x - x0) / width, 0.0, 1.0)


class ControlValves:
    def __init__(self, n: int, vp: ControlValveParams, op: OrificeParams, *,
                 bp_abs_pa: float, charged: bool = True):
        self.n = n
        self.vp = vp
        self.op = op
        cd = op.discharge_coefficient
        self._a = {name: cd * area_of(getattr(vp, name)) for name in (
            "charge_choke_d_m", "arr_charge_choke_d_m", "quick1_d_m", "quick1_vent_d_m", "quick2_d_m",
            "service_d_m", "bc_exhaust_d_m", "accel_release_d_m", "emergency_choke_d_m",
            "emergency_vent_d_m", "emergency_fast_d_m", "emergency_slow_d_m")}
        p_res = bp_abs_pa if charged else ATMOSPHERE_ABS_PA
        ones = np.ones(n)
        self.ar = Chambers((vp.aux_reservoir_m3 + vp.ar_branch_volume_m3) * ones, p_res, AMBIENT_K)
        self.arr = Chambers((vp.accel_release_reservoir_m3 + vp.arr_branch_volume_m3) * ones, p_res, AMBIENT_K)
        self.qs = Chambers(vp.quick_service_chamber_m3 * ones, ATMOSPHERE_ABS_PA, AMBIENT_K)
        self.ec = Chambers(vp.emergency_chamber_m3 * ones, p_res, AMBIENT_K)
        self.bc_stroke_m = np.zeros(n)
        self.bc = Chambers(self._bc_volume(self.bc_stroke_m), ATMOSPHERE_ABS_PA, AMBIENT_K)
        self.x_m = np.zeros(n)           # main piston (with the graduating valve)
        self.slide_m = np.zeros(n)       # slide valve
        self.emergency = np.zeros(n, dtype=bool)
        self.exhausted_kg = 0.0       # cumulative air vented to atmosphere by these valves

    def _bc_volume(self, stroke_m):
        vp = self.vp
        return vp.bc_dead_volume_m3 + vp.bc_branch_volume_m3 + vp.bc_area_m2 * stroke_m

    def chambers(self):
        return (self.ar, self.arr, self.qs, self.ec, self.bc)

    def air_mass_kg(self) -> float:
        return float(sum(c.mass_kg.sum() for c in self.chambers()))

    @property
    def bc_gauge_pa(self) -> np.ndarray:
        return self.bc.pressure_abs_pa - ATMOSPHERE_ABS_PA

    @property
    def ar_gauge_pa(self) -> np.ndarray:
        return self.ar.pressure_abs_pa - ATMOSPHERE_ABS_PA

    # ------------------------------------------------------------------ step
    def _spring_n(self, x):
        vp = self.vp
        # the stabilizing spring holds the valve in release; its rod reaches a stop after stabilizing_travel_m
        stab = (x > 0.0) & (x <= vp.stabilizing_travel_m)
        spring = np.where(stab, vp.stabilizing_spring_preload_n + vp.stabilizing_spring_n_m * x, 0.0)
        return np.where(x < 0.0, -(vp.deceleration_spring_preload_n - vp.deceleration_spring_n_m * x), spring)

    def _velocity(self, net_n, friction_n):
        """Quasi-steady velocity: c v + c2 v|v| = net force beyond Coulomb friction (solved exactly)."""
        vp = self.vp
        eff = np.sign(net_n) * np.maximum(np.abs(net_n) - friction_n, 0.0)
        c, c2 = vp.piston_viscous_damping_n_s_m, vp.piston_acceleration_damping_n_s2_m2
        return np.sign(eff) * (-c + np.sqrt(c * c + 4.0 * c2 * np.abs(eff))) / (2.0 * c2)

    def _move_piston(self, drive_n, dt_s):
        """Piston with lost motion on the slide valve: alone it moves against its own friction; at either
        end of the lost motion it drags the slide valve and both frictions act."""
        vp = self.vp
        g = vp.graduating_travel_m
        net = drive_n - self._spring_n(self.x_m)
        v_alone = self._velocity(net, vp.piston_static_friction_n)
        v_both = self._velocity(net, vp.piston_static_friction_n + vp.slide_valve_static_friction_n)
        x_new = self.x_m + v_alone * dt_s
        fwd = x_new - self.slide_m > g
        back = x_new - self.slide_m < 0.0
        x_drag = self.x_m + v_both * dt_s
        x_new = np.where(fwd, np.maximum(x_drag, self.slide_m + g), x_new)
        x_new = np.where(back, np.minimum(x_drag, self.slide_m), x_new)
        x_new = np.clip(x_new, vp.travel_release_min_m, vp.travel_service_max_m)
        self.slide_m = np.clip(self.slide_m, x_new - g, x_new)
        v = (x_new - self.x_m) / dt_s
        self.x_m = x_new
        return v

    def step(self, dt_s: float, bp_abs_pa: np.ndarray, bp_k: np.ndarray):
        """Advance by dt_s with the brake pipe at the tees given; returns (mass, enthalpy) flows into the pipe."""
        vp, a, lin = self.vp, self._a, self.op.linear_pressure_ratio
        atm, t_atm = ATMOSPHERE_ABS_PA, AMBIENT_K
        p_ar, t_ar = self.ar.pressure_abs_pa, self.ar.temperature_k
        p_arr, t_arr = self.arr.pressure_abs_pa, self.arr.temperature_k
        p_qs, t_qs = self.qs.pressure_abs_pa, self.qs.temperature_k
        p_ec, t_ec = self.ec.pressure_abs_pa, self.ec.temperature_k
        p_bc, t_bc = self.bc.pressure_abs_pa, self.bc.temperature_k
        bc_g = p_bc - atm

        # main piston and slide valve; ports follow the slide valve, the graduating valve the lost motion
        v = self._move_piston((p_ar - bp_abs_pa) * vp.piston_area_m2, dt_s)
        x, w = self.slide_m, vp.port_ramp_m
        graduating = _ramp(self.x_m - self.slide_m, 0.5 * vp.graduating_travel_m - 0.5 * w, w)
        release = 1.0 - _ramp(x, vp.x_release_close_m - w, w)
        # stage I acts only on the application stroke (the slide valve covers it on the way back)
        quick1 = _ramp(x, vp.x_quick1_open_m, w) * (1.0 - _ramp(x, vp.x_quick1_close_m, w)) * (v > 0.0)
        quick2 = _ramp(x, vp.x_quick2_open_m, w) * (bc_g < vp.quick2_cutoff_gauge_pa)
        service = _ramp(x, vp.x_service_open_m, w) * graduating
        accel = (1.0 - _ramp(x, vp.x_accel_release_m, w)) * (bc_g > vp.accel_release_min_bc_gauge_pa)

        # emergency valve: trip on a fast fall, reset once the pipe is recharged above the chamber
        self.emergency |= (p_ec - bp_abs_pa) > vp.emergency_trip_pa
        self.emergency &= ~(bp_abs_pa > p_ec + 10e3)
        em = self.emergency.astype(float)

        q_chg = orifice_mass_flow(bp_abs_pa, bp_k, p_ar, t_ar, a["charge_choke_d_m"] * release, lin)
        q_arr = orifice_mass_flow(bp_abs_pa, bp_k, p_arr, t_arr, a["arr_charge_choke_d_m"] * release, lin)
        q_arr = np.maximum(q_arr, 0.0)                       # check valve: ARR only charges from BP here
        q_acc = np.maximum(orifice_mass_flow(p_arr, t_arr, bp_abs_pa, bp_k, a["accel_release_d_m"] * accel, lin), 0.0)
        q_q1 = orifice_mass_flow(bp_abs_pa, bp_k, p_qs, t_qs, a["quick1_d_m"] * quick1, lin)
        q_qv = orifice_mass_flow(p_qs, t_qs, atm, t_atm, a["quick1_vent_d_m"], lin)
        q_q2 = np.maximum(orifice_mass_flow(bp_abs_pa, bp_k, p_bc, t_bc, a["quick2_d_m"] * quick2, lin), 0.0)
        bc_feed_area = a["service_d_m"] * service + em * np.where(
            bc_g < vp.emergency_stage_gauge_pa, a["emergency_fast_d_m"], a["emergency_slow_d_m"])
        q_srv = np.maximum(orifice_mass_flow(p_ar, t_ar, p_bc, t_bc, bc_feed_area, lin), 0.0)
        q_exh = orifice_mass_flow(p_bc, t_bc, atm, t_atm, a["bc_exhaust_d_m"] * release * (1.0 - em), lin)
        q_ec = orifice_mass_flow(bp_abs_pa, bp_k, p_ec, t_ec, a["emergency_choke_d_m"], lin)
        q_ev = orifice_mass_flow(bp_abs_pa, bp_k, atm, t_atm, a["emergency_vent_d_m"] * em, lin)
        q_ev = np.maximum(q_ev, 0.0)

        self.ar.add_inflow(q_chg - q_srv, np.where(q_chg >= 0, bp_k, t_bc))
        self.arr.add_inflow(q_arr - q_acc, bp_k)
        self.qs.add_inflow(q_q1 - q_qv, bp_k)
        self.ec.add_inflow(q_ec, bp_k)
        self.bc.add_inflow(q_q2 + q_srv - q_exh, np.where(q_q2 > 0, bp_k, t_ar))

        # flows into the pipe and the enthalpy they carry (upstream temperature)
        q_pipe = -q_chg - q_arr + q_acc - q_q1 - q_q2 - q_ec - q_ev
        h_pipe = CP_AIR_J_KGK * (
            np.where(q_chg > 0, -q_chg * bp_k, -q_chg * t_ar)
            - q_arr * bp_k + q_acc * t_arr
            + np.where(q_q1 > 0, -q_q1 * bp_k, -q_q1 * t_qs)
            - q_q2 * bp_k
            + np.where(q_ec > 0, -q_ec * bp_k, -q_ec * t_ec)
            - q_ev * bp_k)
        self.exhausted_kg += dt_s * float(np.sum(q_qv + q_exh + q_ev))

        # brake cylinder piston: quasi-static stroke inside the friction band
        force = np.maximum(bc_g, 0.0) * vp.bc_area_m2 - vp.bc_release_spring_preload_n
        lo = (force - vp.bc_piston_friction_n) / vp.bc_release_spring_n_m
        hi = (force + vp.bc_piston_friction_n) / vp.bc_release_spring_n_m
        self.bc_stroke_m = np.clip(np.clip(self.bc_stroke_m, lo, hi), 0.0, vp.bc_stroke_m)

        tau = vp.chamber_thermal_tau_s
        for ch in (self.ar, self.arr, self.qs, self.ec):
            ch.advance(dt_s, AMBIENT_K, tau)
        self.bc.advance(dt_s, AMBIENT_K, tau, new_volume_m3=self._bc_volume(self.bc_stroke_m))
        return q_pipe, h_pipe
