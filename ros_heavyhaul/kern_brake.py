"""Compiled (numba) round of a brake sub-model: n integration steps of valves, port relay valves and pipe,
with brake/release event detection at every step (see ``brake_submodel.py``)."""

from __future__ import annotations

import numpy as np
from numba import njit

from . import kern_pipe, kern_valve
from .kern_gas import CP, G, orifice
from .parameters import AMBIENT_K, ATMOSPHERE_ABS_PA

# columns of the relay table (one row per relay valve at a port; R_OWNED 1 = the ledger counts its flow)
R_CELL, R_TARGET, R_SUP_P, R_SUP_T, R_A_CHG, R_A_EXH, R_A_VENT, R_DEAD, R_SPAN, R_OWNED = range(10)


@njit(cache=True)
def brake_round(n_sub, dt, t0_ns, dt_sub_ns,
                m, q, e, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi,
                tee, x, slide, em, stroke, cm, ce, cv, vpar, w_lo, w_hi,
                relays, lin,
                bc_max, brake_start, release_start, applying, releasing, bc_at_release, threshold,
                bc_hist, acc):
    """``acc`` accumulates, for the owned cells, valves and ports only: [valves vented, ports out - in,
    front face out, rear face out] in kg. ``bc_hist[sub, j]`` gets valve j's cylinder pressure [Pa gauge]
    at the end of step ``sub``."""
    n = m.size
    nw = x.size
    atm = ATMOSPHERE_ABS_PA
    rho = np.empty(n)
    u = np.empty(n)
    p = np.empty(n)
    t = np.empty(n)
    bp_p = np.empty(nw)
    bp_t = np.empty(nw)
    qv = np.empty(nw)
    hv = np.empty(nw)
    src_m = np.empty(n)
    src_e = np.empty(n)
    work = np.empty((kern_pipe.WORK_ROWS, n + 2))
    # the pipe state is needed only where valves and ports act: those cells alone (kern_pipe.cell_state, as the
    # pipe step itself converts them)
    cells = np.empty(nw + relays.shape[0], dtype=np.int64)
    for j in range(nw):
        cells[j] = tee[j]
    for r in range(relays.shape[0]):
        cells[nw + r] = int(relays[r, R_CELL])
    for sub in range(n_sub):
        for c in cells:
            rho[c], u[c], p[c], t[c], _ = kern_pipe.cell_state(m[c], q[c], e[c], 1.0 / vol[c], pvol[c])
        src_m[:] = 0.0
        src_e[:] = 0.0
        for j in range(nw):
            bp_p[j] = p[tee[j]]
            bp_t[j] = t[tee[j]]
        if nw:
            acc[0] += kern_valve.step(dt, bp_p, bp_t, x, slide, em, stroke, cm, ce, cv, vpar, w_lo, w_hi, qv, hv)
            for j in range(nw):
                src_m[tee[j]] += qv[j]
                src_e[tee[j]] += hv[j]
        for r in range(relays.shape[0]):
            c = int(relays[r, R_CELL])
            err = relays[r, R_TARGET] - (p[c] - atm)
            span = relays[r, R_SPAN]
            open_chg = min(max((err - relays[r, R_DEAD]) / span, 0.0), 1.0)
            open_exh = min(max((-err - relays[r, R_DEAD]) / span, 0.0), 1.0)
            q_in = max(orifice(relays[r, R_SUP_P], relays[r, R_SUP_T], p[c], t[c], relays[r, R_A_CHG] * open_chg, lin), 0.0)
            q_out = max(orifice(p[c], t[c], atm, AMBIENT_K, relays[r, R_A_EXH] * open_exh + relays[r, R_A_VENT], lin), 0.0)
            src_m[c] += q_in - q_out
            src_e[c] += CP * (q_in * relays[r, R_SUP_T] - q_out * t[c])
            if relays[r, R_OWNED] > 0.5:
                acc[1] += dt * (q_out - q_in)
        mf, mb = kern_pipe.step(m, q, e, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi, src_m, src_e, dt, work)
        acc[2] -= mf
        acc[3] += mb
        t_ns = t0_ns + (sub + 1) * dt_sub_ns
        for j in range(nw):
            bc = (G - 1.0) * ce[kern_valve.BC, j] / cv[kern_valve.BC, j] - atm
            bc_hist[sub, j] = bc
            if bc > bc_max[j]:
                bc_max[j] = bc
            if applying and brake_start[j] < 0 and bc > threshold:
                brake_start[j] = t_ns
            if releasing and release_start[j] < 0 and bc < bc_at_release[j] - threshold:
                release_start[j] = t_ns
