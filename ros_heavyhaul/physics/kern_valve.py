"""Compiled (numba) kernel of the 120-1 control valves of a block of wagons (model in ``control_valve.py``).

Chambers are rows of ``cm`` (mass [kg]), ``ce`` (internal energy [J]) and ``cv`` (volume [m^3]):
AR auxiliary reservoir, ARR accelerated-release reservoir, QS quick-service chamber, EC emergency
chamber, BC brake cylinder, Z3 the accelerated-release valve's chamber on the cylinder's exhaust path.
Every orifice flow carries the enthalpy of its upstream side.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from ros_heavyhaul.physics.kernel_cache import skip_blas_probe
from ros_heavyhaul.physics.kern_gas import CP, CV, G, R, leak_cda_m2, orifice
from ros_heavyhaul.physics.parameters import AmbientParams, ControlValveParams, OrificeParams, area_of

skip_blas_probe()

AR, ARR, QS, EC, BC, Z3 = 0, 1, 2, 3, 4, 5
N_CHAMBERS = 6
BC_VOLUME_PER_MS = 1.05   # [A] largest brake-cylinder volume ratio per millisecond (piston and rigging inertia)


def packed_name(name: str) -> str:
    """A ControlValveParams field's name in the packed record, by one rule: a piston's diameter (``*_diameter_m``)
    packs as its area (``*_area_m2``, the group's property of that name), a port's or choke's (``*_d_m``) as its
    discharge coefficient times its area (``*_cda_m2``), a leak's free-air flow (``*_free_air_l_min``) as the Cd x
    area of the orifice that passes it (``*_cda_m2``, ``kern_gas.leak_cda_m2``); every other field as it is."""
    for suffix, packed in (("_diameter_m", "_area_m2"), ("_d_m", "_cda_m2"), ("_free_air_l_min", "_cda_m2")):
        if name.endswith(suffix):
            return name[: -len(suffix)] + packed
    return name


# the packed parameters of one valve: a record (numba reads ``v.field`` at a fixed offset), one per valve: every
# ControlValveParams field by ``packed_name``, then the orifices' linearization and the ambient air
PARAMS_DTYPE = np.dtype([(packed_name(f.name), np.float64) for f in dataclasses.fields(ControlValveParams)]
                        + [(name, np.float64) for name in ("linear_pressure_ratio", "pressure_abs_pa", "temperature_k")])


def pack_table(vps, op: OrificeParams, amb: AmbientParams) -> np.ndarray:
    """One record of packed parameters (PARAMS_DTYPE) per valve (``vps``: each valve's ControlValveParams; a
    record is packed once per distinct parameter set)."""
    rows: dict[int, np.ndarray] = {}
    table = np.zeros(len(vps), dtype=PARAMS_DTYPE)
    for i, vp in enumerate(vps):
        key = id(vp)
        if key not in rows:
            rows[key] = pack(vp, op, amb)
        table[i] = rows[key][0]
    return table


def pack(vp: ControlValveParams, op: OrificeParams, amb: AmbientParams) -> np.ndarray:
    """The record of one valve's parameters (``packed_name``), with the discharge coefficient applied to its
    ports' areas."""
    rec = np.zeros(1, dtype=PARAMS_DTYPE)
    for f in dataclasses.fields(vp):
        name, value = packed_name(f.name), getattr(vp, f.name)
        if f.name.endswith("_diameter_m"):
            value = getattr(vp, name)
        elif f.name.endswith("_d_m"):
            value = op.discharge_coefficient * area_of(value)
        elif f.name.endswith("_free_air_l_min"):
            value = leak_cda_m2(value, op, amb)
        rec[name] = value
    rec["linear_pressure_ratio"] = op.linear_pressure_ratio
    rec["pressure_abs_pa"] = amb.pressure_abs_pa
    rec["temperature_k"] = amb.temperature_k
    return rec


@njit(cache=True, inline="always")
def bc_rest_volume_m3(v):
    """The brake cylinder's volume with its piston on the release stop: its clearance and the valve-BC branch."""
    return v.bc_dead_volume_m3 + v.bc_branch_volume_m3


@njit(cache=True)
def rest_volumes_m3(v):
    """The six chambers' volumes [m^3] of a valve at rest (its packed record), in the chambers' order: each
    reservoir with its branch pipe, the brake cylinder on its release stop."""
    return (v.aux_reservoir_m3 + v.ar_branch_volume_m3, v.accel_release_reservoir_m3 + v.arr_branch_volume_m3,
            v.quick_service_chamber_m3, v.emergency_chamber_m3, bc_rest_volume_m3(v), v.z3_chamber_m3)


@njit(cache=True)
def bc_volume_m3(v, travel_m):
    """The brake cylinder's volume [m^3] with its piston ``travel_m`` from the release stop."""
    return bc_rest_volume_m3(v) + v.bc_area_m2 * travel_m


@njit(cache=True)
def _ramp(x, x0, w):
    return min(max((x - x0) / w, 0.0), 1.0)


@njit(cache=True)
def _spring(x, towards_service, v):
    """Force of the piston's springs on it at x [N, towards service positive]. At the rest position (x = 0)
    both are preloaded against their stops: leaving it towards service takes the stabilizing spring's
    preload, towards accelerated release the deceleration spring's."""
    if x > 0.0 or (x == 0.0 and towards_service):
        return -(v.stabilizing_spring_preload_n + v.stabilizing_spring_n_m * x) if x <= v.stabilizing_travel_m else 0.0
    return v.deceleration_spring_preload_n - v.deceleration_spring_n_m * x


@njit(cache=True)
def _velocity(net, friction, v):
    eff = abs(net) - friction
    if eff <= 0.0:
        return 0.0
    c, c2 = v.piston_viscous_damping_n_s_m, v.piston_acceleration_damping_n_s2_m2
    return math.copysign((-c + math.sqrt(c * c + 4.0 * c2 * eff)) / (2.0 * c2), net)


@njit(cache=True)
def bc_travel(f, v):
    """The cylinder piston's travel [m] where the rod force ``f`` [N] (pressure times area less the release spring's
    preload) is held: by the release spring alone up to the shoes' contact (``bc_stroke_m``), beyond it by the
    spring and the rigging's elasticity together (compliance c = ``bc_rigging_compliance_m_per_n``, stiffness 1 / c;
    0: rigid,
    the travel stops there). Negative below the preload (the caller holds the piston on its stop)."""
    k, c = v.bc_release_spring_n_m, v.bc_rigging_compliance_m_per_n
    s = f / k
    if s <= v.bc_stroke_m:
        return s
    return v.bc_stroke_m + (f - k * v.bc_stroke_m) * c / (1.0 + k * c)


BALANCE_TOL_M = 1e-12      # the piston balance's tolerance on travel (numerics, not physics: 1e-11 of a stroke)
BALANCE_MAX_ITER = 60


@njit(cache=True)
def _band(p_abs, v):
    """The cylinder piston's friction band of travel [m] at an absolute pressure: (lo, hi), the travels where
    the rod force less and plus the piston's friction is held (``bc_travel``)."""
    force = max(p_abs - v.pressure_abs_pa, 0.0) * v.bc_area_m2 - v.bc_release_spring_preload_n
    return bc_travel(force - v.bc_piston_friction_n, v), bc_travel(force + v.bc_piston_friction_n, v)


@njit(cache=True)
def bc_piston_balance(p_abs, vol_m3, stroke_m, v_min_m3, v_max_m3, v):
    """The cylinder's volume [m^3] after its quasi-static piston moves over a step: the piston, at ``stroke_m``
    in a cylinder of ``vol_m3`` at ``p_abs``, stays where it is while that lies in its friction band
    (``_band``); outside it, it moves to where the band's edge holds it at the pressure the move itself leaves
    (the air expanded or compressed isentropically, p V^gamma constant), never beyond the step's volume limits
    ``v_min_m3``..``v_max_m3`` nor below the release stop. Taking the band at the pressure before the move
    overshoots: an outstroke to the balance of the unexpanded air leaves the expanded air well below it (a 35
    kPa cylinder fell to 13 kPa as the piston left its stop). The band's edge falls as the piston moves out and
    rises as it moves in, so the balance is bracketed by the start and the unexpanded target; it is found there by
    regula falsi with the Illinois modification (superlinear, a few evaluations where bisection took 40), to
    ``BALANCE_TOL_M`` of travel."""
    lo0, hi0 = _band(p_abs, v)
    if lo0 <= stroke_m <= hi0 or (stroke_m <= 0.0 and lo0 <= 0.0):
        return vol_m3
    out = stroke_m < lo0
    a, b = stroke_m, max(lo0 if out else hi0, 0.0)
    fa = _balance_gap(a, p_abs, vol_m3, v_min_m3, v_max_m3, out, v)
    fb = _balance_gap(b, p_abs, vol_m3, v_min_m3, v_max_m3, out, v)
    s = b
    if fa * fb < 0.0:
        for _ in range(BALANCE_MAX_ITER):
            s = b - fb * (b - a) / (fb - fa)
            fs = _balance_gap(s, p_abs, vol_m3, v_min_m3, v_max_m3, out, v)
            if abs(fs) < BALANCE_TOL_M:
                break
            if fs * fb < 0.0:          # the root between b and s: a takes b's place
                a, fa = b, fb
            else:                      # the same end kept again: halve its value (Illinois)
                fa *= 0.5
            b, fb = s, fs
    s = max(s, 0.0)
    return min(max(bc_volume_m3(v, s), v_min_m3), v_max_m3)


@njit(cache=True, inline="always")
def _balance_gap(m, p_abs, vol_m3, v_min_m3, v_max_m3, out, v):
    """How far the band's edge lies beyond a travel ``m`` [m] at the pressure the move to it leaves (positive:
    the piston would move further out when ``out``, further in otherwise, as the sign of the edge less m)."""
    vm = min(max(bc_volume_m3(v, m), v_min_m3), v_max_m3)
    lo, hi = _band(p_abs * (vol_m3 / vm) ** G, v)
    return (lo if out else hi) - m


@njit(cache=True, inline="always")
def exhaust_path(q_rel, q_exh, p_bc, p_z3, atm, t_rel, t_exh, inv_v_bc, inv_v_z3, dt):
    """The flows [kg/s] of the cylinder's exhaust path over a step of dt, taken implicitly: brake cylinder -> Z3
    chamber (release port, ``q_rel`` explicit) and Z3 -> atmosphere (``q_exh``), the two stiffest pairs of the
    valve (``physics/stability.py``: explicit limits 2.1 and 4.0 ms). Each orifice is frozen at its secant
    conductance g = q / dp and the two pressures are stepped by backward Euler (a 2 x 2 solve), so the small Z3
    chamber passes what the cylinder sends at any step, never overshooting balance; for steps well below the
    limits the explicit flows. ``t_rel``, ``t_exh``: the upstream temperatures of the two flows [K]."""
    d0 = p_bc - p_z3
    e0 = p_z3 - atm
    g1 = q_rel / d0 if d0 != 0.0 else 0.0
    g2 = q_exh / e0 if e0 != 0.0 else 0.0
    a = dt * G * R * t_rel * inv_v_bc * g1
    b = dt * G * R * t_rel * inv_v_z3 * g1
    c = dt * G * R * t_exh * inv_v_z3 * g2
    e = (e0 * (1.0 + a + b) + b * d0) / ((1.0 + c) * (1.0 + a + b) - b * c)
    d = (d0 + c * e) / (1.0 + a + b)
    return g1 * d, g2 * e


@njit(cache=True)
def step(dt, bp_p, bp_t, vs, vtab, w_lo, w_hi, q_pipe, h_pipe):
    """Advance every valve of ``vs`` (contracts.ValveState, in place) by dt with the pipe at the tees (bp_p
    absolute, bp_t); fills the mass and enthalpy flows into the pipe; returns the air valves w_lo..w_hi-1 vented
    to atmosphere [kg]. ``vtab[i]``: valve i's packed parameters (``pack``; a train may mix brake equipment).
    Every flow is explicit but the cylinder's exhaust path (``exhaust_path``)."""
    x, slide, em, em_y, stroke, cm, ce, cv = vs
    bc_ratio = BC_VOLUME_PER_MS ** (dt / 1e-3)
    vented = 0.0
    dmc = np.zeros(N_CHAMBERS)
    dec_ = np.zeros(N_CHAMBERS)
    pc = np.empty(N_CHAMBERS)
    tc = np.empty(N_CHAMBERS)
    for i in range(x.size):
        v = vtab[i]
        atm, t_atm, lin = v.pressure_abs_pa, v.temperature_k, v.linear_pressure_ratio
        for c in range(N_CHAMBERS):
            pc[c] = (G - 1.0) * ce[c, i] / cv[c, i]
            tc[c] = ce[c, i] / (cm[c, i] * CV)
            dmc[c] = 0.0
            dec_[c] = 0.0
        pb, tb = bp_p[i], bp_t[i]
        bc_g = pc[BC] - atm
        # piston with lost motion on the slide valve
        push = (pc[AR] - pb) * v.piston_area_m2
        net = push + _spring(x[i], True, v)
        if net <= 0.0:
            net = min(push + _spring(x[i], False, v), 0.0)
        v_alone = _velocity(net, v.piston_static_friction_n, v)
        # leaving a service or lap position for release takes the valve's release margin on top of the frictions
        detent = v.release_margin_pa * v.piston_area_m2 if (net < 0.0 and slide[i] > v.x_release_close_m) else 0.0
        v_both = _velocity(net, v.piston_static_friction_n + v.slide_valve_static_friction_n + detent, v)
        g = v.graduating_travel_m
        x_new = x[i] + v_alone * dt
        if x_new - slide[i] > g:
            x_new = max(x[i] + v_both * dt, slide[i] + g)
        elif x_new - slide[i] < 0.0:
            x_new = min(x[i] + v_both * dt, slide[i])
        if x_new * x[i] < 0.0:          # a piston crossing the rest position stops there: its springs change
            x_new = 0.0
        x_new = min(max(x_new, v.travel_release_min_m), v.travel_service_max_m)
        slide[i] = min(max(slide[i], x_new - g), x_new)
        x[i] = x_new
        s, w = slide[i], v.port_ramp_m
        grad_open = _ramp(x[i] - s, 0.5 * g - 0.5 * w, w)
        release = 1.0 - _ramp(s, v.x_release_close_m - w, w)
        # quick service I: the graduating valve uncovers it as the piston runs over its lost motion, before the
        # slide valve moves, with the slide valve in its release position (not in accelerated release, where
        # the piston returning to rest also runs over its lost motion); the slide valve closes it on its way to
        # service
        quick1 = (_ramp(x[i] - s, v.x_quick1_open_m, w) * (1.0 - _ramp(s, v.x_quick1_close_m, w))
                  * _ramp(s, v.x_accel_release_m, w))
        quick2 = _ramp(s, v.x_quick2_open_m, w) * (1.0 if bc_g < v.quick2_cutoff_gauge_pa else 0.0)
        service = _ramp(s, v.x_service_open_m, w) * grad_open
        # accelerated release: its valve is held open by the Z3 chamber, which the cylinder's exhaust fills
        accel = (1.0 - _ramp(s, v.x_accel_release_m, w)) * (1.0 if pc[Z3] - atm > v.accel_release_min_z3_gauge_pa else 0.0)
        # emergency valve: its piston (emergency chamber against the pipe, on a preloaded spring) must travel to
        # the pilot and vent valves; a fall fast enough to hold it there trips the vent, which stays open until
        # the pipe is recharged above the chamber
        if em[i] == 0:
            f_em = (pc[EC] - pb) * v.emergency_piston_area_m2 - v.emergency_spring_preload_n - v.emergency_spring_n_m * em_y[i]
            if f_em > v.emergency_piston_friction_n:
                em_y[i] += dt * (f_em - v.emergency_piston_friction_n) / v.emergency_damping_n_s_m
            elif f_em < -v.emergency_piston_friction_n and em_y[i] > 0.0:
                em_y[i] = max(em_y[i] + dt * (f_em + v.emergency_piston_friction_n) / v.emergency_damping_n_s_m, 0.0)
            if em_y[i] >= v.emergency_vent_travel_m:
                em_y[i] = v.emergency_vent_travel_m
                em[i] = 1
        elif pb > pc[EC] + 10e3:
            em[i] = 0
            em_y[i] = 0.0
        emf = float(em[i])
        q_chg = orifice(pb, tb, pc[AR], tc[AR], v.charge_choke_cda_m2 * release, lin)
        q_arr = max(orifice(pb, tb, pc[ARR], tc[ARR], v.arr_charge_choke_cda_m2 * release, lin), 0.0)
        q_acc = max(orifice(pc[ARR], tc[ARR], pb, tb, v.accel_release_cda_m2 * accel, lin), 0.0)
        q_q1 = orifice(pb, tb, pc[QS], tc[QS], v.quick1_cda_m2 * quick1, lin)
        q_qv = orifice(pc[QS], tc[QS], atm, t_atm, v.quick1_vent_cda_m2, lin)
        q_q2 = max(orifice(pb, tb, pc[BC], tc[BC], v.quick2_cda_m2 * quick2, lin), 0.0)
        feed = v.service_cda_m2 * service + emf * (v.emergency_fast_cda_m2 if bc_g < v.emergency_stage_gauge_pa else v.emergency_slow_cda_m2)
        q_srv = max(orifice(pc[AR], tc[AR], pc[BC], tc[BC], feed, lin), 0.0)
        q_rel = orifice(pc[BC], tc[BC], pc[Z3], tc[Z3], v.bc_release_port_cda_m2 * release * (1.0 - emf), lin)   # BC -> Z3
        q_exh = orifice(pc[Z3], tc[Z3], atm, t_atm, v.bc_exhaust_cda_m2, lin)                              # Z3 -> air
        q_rel, q_exh = exhaust_path(q_rel, q_exh, pc[BC], pc[Z3], atm, tc[BC] if q_rel >= 0.0 else tc[Z3],
                                    tc[Z3] if q_exh >= 0.0 else t_atm, 1.0 / cv[BC, i], 1.0 / cv[Z3, i], dt)
        q_ec = orifice(pb, tb, pc[EC], tc[EC], v.emergency_choke_cda_m2, lin)
        q_ev = max(orifice(pb, tb, atm, t_atm, v.emergency_vent_cda_m2 * emf, lin), 0.0)
        # enthalpy of each flow from its upstream side: (from, to, flow a->b, T_a, T_b)
        qp = 0.0
        hp = 0.0
        # pipe <-> chamber flows (positive = out of the pipe)
        for c, qf in ((AR, q_chg), (ARR, q_arr), (QS, q_q1), (BC, q_q2), (EC, q_ec)):
            tu = tb if qf >= 0.0 else tc[c]
            dmc[c] += qf
            dec_[c] += qf * CP * tu
            qp -= qf
            hp -= qf * CP * tu
        qp += q_acc                       # ARR -> pipe
        hp += q_acc * CP * tc[ARR]
        dmc[ARR] -= q_acc
        dec_[ARR] -= q_acc * CP * tc[ARR]
        qp -= q_ev                        # pipe -> atmosphere
        hp -= q_ev * CP * tb
        dmc[AR] -= q_srv                  # AR -> BC
        dec_[AR] -= q_srv * CP * tc[AR]
        dmc[BC] += q_srv
        dec_[BC] += q_srv * CP * tc[AR]
        tu = tc[BC] if q_rel >= 0.0 else tc[Z3]      # BC <-> Z3
        dmc[BC] -= q_rel
        dec_[BC] -= q_rel * CP * tu
        dmc[Z3] += q_rel
        dec_[Z3] += q_rel * CP * tu
        for c, qf in ((QS, q_qv), (Z3, q_exh)):     # chamber <-> atmosphere
            tu = tc[c] if qf >= 0.0 else t_atm
            dmc[c] -= qf
            dec_[c] -= qf * CP * tu
        if w_lo <= i < w_hi:
            vented += dt * (q_qv + q_exh + q_ev)
        # leaks of the cylinder and the reservoir to the atmosphere (none by default)
        for c, a_leak in ((BC, v.bc_leak_cda_m2), (AR, v.ar_leak_cda_m2)):
            if a_leak > 0.0:
                qf = orifice(pc[c], tc[c], atm, t_atm, a_leak, lin)
                tu = tc[c] if qf >= 0.0 else t_atm
                dmc[c] -= qf
                dec_[c] -= qf * CP * tu
                if w_lo <= i < w_hi:
                    vented += dt * qf
        q_pipe[i] = qp
        h_pipe[i] = hp
        # brake cylinder piston: quasi-static travel inside its friction band, past the shoes' contact against
        # the rigging's elasticity too; where it moves, it stops where the air, expanded or compressed by the
        # move, holds it (``bc_piston_balance``), at most a 5 % volume change per millisecond
        v_lo = cv[BC, i] / bc_ratio
        v_hi = cv[BC, i] * bc_ratio
        new_v = bc_piston_balance(pc[BC], cv[BC, i], stroke[i], v_lo, v_hi, v)
        stroke[i] = (new_v - bc_rest_volume_m3(v)) / v.bc_area_m2
        ce[BC, i] *= (cv[BC, i] / new_v) ** (G - 1.0)
        cv[BC, i] = new_v
        # the air relaxes to the wall temperature, faster in a chamber being filled (the inflow's jet stirs it)
        relax = dt / (v.chamber_thermal_tau_s + dt)
        relax_fill = dt / (v.chamber_fill_thermal_tau_s + dt)
        for c in range(N_CHAMBERS):
            cm[c, i] = max(cm[c, i] + dt * dmc[c], 1e-12)
            ce[c, i] += dt * dec_[c]
            ce[c, i] += (cm[c, i] * CV * t_atm - ce[c, i]) * (relax_fill if dmc[c] > 0.0 else relax)
    return vented
