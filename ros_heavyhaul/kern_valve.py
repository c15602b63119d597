"""Compiled (numba) kernel of the 120-1 control valves of a block of wagons (model in ``control_valve.py``).

Chambers are rows of ``cm`` (mass [kg]), ``ce`` (internal energy [J]) and ``cv`` (volume [m^3]):
AR auxiliary reservoir, ARR accelerated-release reservoir, QS quick-service chamber, EC emergency
chamber, BC brake cylinder, Z3 the accelerated-release valve's chamber on the cylinder's exhaust path.
Every orifice flow carries the enthalpy of its upstream side.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kern_gas import CP, CV, G, orifice
from .parameters import AMBIENT_K, ATMOSPHERE_ABS_PA, ControlValveParams, OrificeParams, area_of

AR, ARR, QS, EC, BC, Z3 = 0, 1, 2, 3, 4, 5
N_CHAMBERS = 6
BC_VOLUME_PER_MS = 1.05   # [A] largest brake-cylinder volume ratio per millisecond (piston and rigging inertia)

_FIELDS = (
    "piston_area", "f_piston", "f_slide", "c_visc", "c_quad", "stab_pre", "stab_k", "stab_travel", "dec_pre",
    "dec_k", "x_max", "x_min", "grad", "ramp", "x_rel", "x_q1o", "x_q1c", "x_q2", "x_srv", "x_acc",
    "a_chg", "a_arrc", "a_q1", "a_q1v", "a_q2", "a_srv", "a_exh", "a_acc", "a_ecc", "a_ev", "a_ef", "a_es",
    "q2_cut", "acc_min", "em_trip", "em_stage", "bc_area", "bc_fric", "bc_k", "bc_pre", "bc_stroke",
    "bc_v0", "tau", "lin", "a_rel")
# indices into the packed parameter vector (numba reads them as compile-time constants)
I_PISTON_AREA = 0
I_F_PISTON = 1
I_F_SLIDE = 2
I_C_VISC = 3
I_C_QUAD = 4
I_STAB_PRE = 5
I_STAB_K = 6
I_STAB_TRAVEL = 7
I_DEC_PRE = 8
I_DEC_K = 9
I_X_MAX = 10
I_X_MIN = 11
I_GRAD = 12
I_RAMP = 13
I_X_REL = 14
I_X_Q1O = 15
I_X_Q1C = 16
I_X_Q2 = 17
I_X_SRV = 18
I_X_ACC = 19
I_A_CHG = 20
I_A_ARRC = 21
I_A_Q1 = 22
I_A_Q1V = 23
I_A_Q2 = 24
I_A_SRV = 25
I_A_EXH = 26
I_A_ACC = 27
I_A_ECC = 28
I_A_EV = 29
I_A_EF = 30
I_A_ES = 31
I_Q2_CUT = 32
I_ACC_MIN = 33
I_EM_TRIP = 34
I_EM_STAGE = 35
I_BC_AREA = 36
I_BC_FRIC = 37
I_BC_K = 38
I_BC_PRE = 39
I_BC_STROKE = 40
I_BC_V0 = 41
I_TAU = 42
I_LIN = 43
I_A_REL = 44


def pack(vp: ControlValveParams, op: OrificeParams) -> np.ndarray:
    cd = op.discharge_coefficient
    a = lambda d: cd * area_of(d)  # noqa: E731
    vals = dict(
        piston_area=vp.piston_area_m2, f_piston=vp.piston_static_friction_n, f_slide=vp.slide_valve_static_friction_n,
        c_visc=vp.piston_viscous_damping_n_s_m, c_quad=vp.piston_acceleration_damping_n_s2_m2,
        stab_pre=vp.stabilizing_spring_preload_n, stab_k=vp.stabilizing_spring_n_m, stab_travel=vp.stabilizing_travel_m,
        dec_pre=vp.deceleration_spring_preload_n, dec_k=vp.deceleration_spring_n_m, x_max=vp.travel_service_max_m,
        x_min=vp.travel_release_min_m, grad=vp.graduating_travel_m, ramp=vp.port_ramp_m, x_rel=vp.x_release_close_m,
        x_q1o=vp.x_quick1_open_m, x_q1c=vp.x_quick1_close_m, x_q2=vp.x_quick2_open_m, x_srv=vp.x_service_open_m,
        x_acc=vp.x_accel_release_m, a_chg=a(vp.charge_choke_d_m), a_arrc=a(vp.arr_charge_choke_d_m),
        a_q1=a(vp.quick1_d_m), a_q1v=a(vp.quick1_vent_d_m), a_q2=a(vp.quick2_d_m), a_srv=a(vp.service_d_m),
        a_exh=a(vp.bc_exhaust_d_m), a_acc=a(vp.accel_release_d_m), a_ecc=a(vp.emergency_choke_d_m),
        a_ev=a(vp.emergency_vent_d_m), a_ef=a(vp.emergency_fast_d_m), a_es=a(vp.emergency_slow_d_m),
        q2_cut=vp.quick2_cutoff_gauge_pa, acc_min=vp.accel_release_min_z3_gauge_pa, em_trip=vp.emergency_trip_pa,
        em_stage=vp.emergency_stage_gauge_pa, bc_area=vp.bc_area_m2, bc_fric=vp.bc_piston_friction_n,
        bc_k=vp.bc_release_spring_n_m, bc_pre=vp.bc_release_spring_preload_n, bc_stroke=vp.bc_stroke_m,
        bc_v0=vp.bc_dead_volume_m3 + vp.bc_branch_volume_m3, tau=vp.chamber_thermal_tau_s,
        lin=op.linear_pressure_ratio, a_rel=a(vp.bc_release_port_d_m))
    return np.array([vals[k] for k in _FIELDS], dtype=np.float64)


@njit(cache=True)
def _ramp(x, x0, w):
    return min(max((x - x0) / w, 0.0), 1.0)


@njit(cache=True)
def _spring(x, v):
    if 0.0 < x <= v[I_STAB_TRAVEL]:
        return v[I_STAB_PRE] + v[I_STAB_K] * x
    if x < 0.0:
        return -(v[I_DEC_PRE] - v[I_DEC_K] * x)
    return 0.0


@njit(cache=True)
def _velocity(net, friction, v):
    eff = abs(net) - friction
    if eff <= 0.0:
        return 0.0
    c, c2 = v[I_C_VISC], v[I_C_QUAD]
    return math.copysign((-c + math.sqrt(c * c + 4.0 * c2 * eff)) / (2.0 * c2), net)


@njit(cache=True)
def step(dt, bp_p, bp_t, x, slide, em, stroke, cm, ce, cv, v, w_lo, w_hi, q_pipe, h_pipe):
    """Advance every valve by dt with the pipe at the tees (bp_p absolute, bp_t); fills the mass and
    enthalpy flows into the pipe; returns the air valves w_lo..w_hi-1 vented to atmosphere [kg]."""
    atm, t_atm, lin = ATMOSPHERE_ABS_PA, AMBIENT_K, v[I_LIN]
    bc_ratio = BC_VOLUME_PER_MS ** (dt / 1e-3)
    vented = 0.0
    dmc = np.zeros(N_CHAMBERS)
    dec_ = np.zeros(N_CHAMBERS)
    pc = np.empty(N_CHAMBERS)
    tc = np.empty(N_CHAMBERS)
    for i in range(x.size):
        for c in range(N_CHAMBERS):
            pc[c] = (G - 1.0) * ce[c, i] / cv[c, i]
            tc[c] = ce[c, i] / (cm[c, i] * CV)
            dmc[c] = 0.0
            dec_[c] = 0.0
        pb, tb = bp_p[i], bp_t[i]
        bc_g = pc[BC] - atm
        # piston with lost motion on the slide valve
        net = (pc[AR] - pb) * v[I_PISTON_AREA] - _spring(x[i], v)
        v_alone = _velocity(net, v[I_F_PISTON], v)
        v_both = _velocity(net, v[I_F_PISTON] + v[I_F_SLIDE], v)
        g = v[I_GRAD]
        x_new = x[i] + v_alone * dt
        if x_new - slide[i] > g:
            x_new = max(x[i] + v_both * dt, slide[i] + g)
        elif x_new - slide[i] < 0.0:
            x_new = min(x[i] + v_both * dt, slide[i])
        x_new = min(max(x_new, v[I_X_MIN]), v[I_X_MAX])
        slide[i] = min(max(slide[i], x_new - g), x_new)
        vel = (x_new - x[i]) / dt
        x[i] = x_new
        s, w = slide[i], v[I_RAMP]
        grad_open = _ramp(x[i] - s, 0.5 * g - 0.5 * w, w)
        release = 1.0 - _ramp(s, v[I_X_REL] - w, w)
        quick1 = _ramp(s, v[I_X_Q1O], w) * (1.0 - _ramp(s, v[I_X_Q1C], w)) * (1.0 if vel > 0.0 else 0.0)
        quick2 = _ramp(s, v[I_X_Q2], w) * (1.0 if bc_g < v[I_Q2_CUT] else 0.0)
        service = _ramp(s, v[I_X_SRV], w) * grad_open
        # accelerated release: its valve is held open by the Z3 chamber, which the cylinder's exhaust fills
        accel = (1.0 - _ramp(s, v[I_X_ACC], w)) * (1.0 if pc[Z3] - atm > v[I_ACC_MIN] else 0.0)
        # emergency valve: trips on a fast fall, resets once the pipe is recharged above its chamber
        if pc[EC] - pb > v[I_EM_TRIP]:
            em[i] = 1
        if pb > pc[EC] + 10e3:
            em[i] = 0
        emf = float(em[i])
        q_chg = orifice(pb, tb, pc[AR], tc[AR], v[I_A_CHG] * release, lin)
        q_arr = max(orifice(pb, tb, pc[ARR], tc[ARR], v[I_A_ARRC] * release, lin), 0.0)
        q_acc = max(orifice(pc[ARR], tc[ARR], pb, tb, v[I_A_ACC] * accel, lin), 0.0)
        q_q1 = orifice(pb, tb, pc[QS], tc[QS], v[I_A_Q1] * quick1, lin)
        q_qv = orifice(pc[QS], tc[QS], atm, t_atm, v[I_A_Q1V], lin)
        q_q2 = max(orifice(pb, tb, pc[BC], tc[BC], v[I_A_Q2] * quick2, lin), 0.0)
        feed = v[I_A_SRV] * service + emf * (v[I_A_EF] if bc_g < v[I_EM_STAGE] else v[I_A_ES])
        q_srv = max(orifice(pc[AR], tc[AR], pc[BC], tc[BC], feed, lin), 0.0)
        q_rel = orifice(pc[BC], tc[BC], pc[Z3], tc[Z3], v[I_A_REL] * release * (1.0 - emf), lin)   # BC -> Z3
        q_exh = orifice(pc[Z3], tc[Z3], atm, t_atm, v[I_A_EXH], lin)                              # Z3 -> air
        q_ec = orifice(pb, tb, pc[EC], tc[EC], v[I_A_ECC], lin)
        q_ev = max(orifice(pb, tb, atm, t_atm, v[I_A_EV] * emf, lin), 0.0)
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
        q_pipe[i] = qp
        h_pipe[i] = hp
        # brake cylinder piston: quasi-static stroke inside its friction band
        force = max(bc_g, 0.0) * v[I_BC_AREA] - v[I_BC_PRE]
        lo = (force - v[I_BC_FRIC]) / v[I_BC_K]
        hi = (force + v[I_BC_FRIC]) / v[I_BC_K]
        target = min(max(min(max(stroke[i], lo), hi), 0.0), v[I_BC_STROKE])
        # the piston follows at most a 5 % volume change per step (it has mass: a full stroke from the
        # release stop then takes some tens of ms), and the air expands or is compressed isentropically,
        # which keeps its energy positive however large the step
        new_v = v[I_BC_V0] + v[I_BC_AREA] * target
        new_v = min(max(new_v, cv[BC, i] / bc_ratio), cv[BC, i] * bc_ratio)
        stroke[i] = (new_v - v[I_BC_V0]) / v[I_BC_AREA]
        ce[BC, i] *= (cv[BC, i] / new_v) ** (G - 1.0)
        cv[BC, i] = new_v
        relax = dt / (v[I_TAU] + dt)
        for c in range(N_CHAMBERS):
            cm[c, i] = max(cm[c, i] + dt * dmc[c], 1e-12)
            ce[c, i] += dt * dec_[c]
            ce[c, i] += (cm[c, i] * CV * t_atm - ce[c, i]) * relax
    return vented
