"""Compiled (numba) kernel of the brake-pipe finite-volume scheme (equations in ``pipe.py``).

State per cell: mass m [kg] (pipe part plus side volume), momentum density q = rho u [kg/(m^2 s)] of the
pipe part, total energy E [J]. Both ends of a segment are closed (end cocks, mirror
ghosts); a sub-model's segment reaches into its neighbours' cells far enough that its own cells never
feel those ends within a round (``brake_submodel.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kern_gas import CP, CV, G, R
from .parameters import MU_AIR_PA_S


@njit(cache=True)
def primitives(m, q, e, vol, pvol, rho, u, p, t):
    for i in range(m.size):
        rho[i] = m[i] / vol[i]
        u[i] = q[i] / rho[i]
        internal = e[i] - 0.5 * rho[i] * u[i] * u[i] * pvol[i]
        t[i] = internal / (m[i] * CV)
        p[i] = rho[i] * R * t[i]


@njit(cache=True)
def _minmod(a, b):
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) < abs(b) else b


@njit(cache=True)
def _rusanov(rl, ul, pl, rr, ur, pr):
    el = pl / (G - 1.0) + 0.5 * rl * ul * ul
    er = pr / (G - 1.0) + 0.5 * rr * ur * ur
    s = max(abs(ul) + math.sqrt(G * pl / rl), abs(ur) + math.sqrt(G * pr / rr))
    fm = 0.5 * (rl * ul + rr * ur) - 0.5 * s * (rr - rl)
    fq = 0.5 * (rl * ul * ul + pl + rr * ur * ur + pr) - 0.5 * s * (rr * ur - rl * ul)
    fe = 0.5 * (ul * (el + pl) + ur * (er + pr)) - 0.5 * s * (er - el)
    return fm, fq, fe


@njit(cache=True)
def rates(m, q, e, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi, src_m, src_e, dm, dq, de, fr):
    """Time derivatives of (m, q, e) and the friction rate of a segment with closed ends (end cocks: no
    mass or energy flux, pressure force only); returns the mass flow through faces ``f_lo`` and ``f_hi``
    [kg/s] (towards the rear positive; face f lies in front of cell f)."""
    n = m.size
    rho = np.empty(n + 2)
    u = np.empty(n + 2)
    p = np.empty(n + 2)
    t = np.empty(n)
    primitives(m, q, e, vol, pvol, rho[1:-1], u[1:-1], p[1:-1], t)
    rho[0], u[0], p[0] = rho[1], -u[1], p[1]
    rho[n + 1], u[n + 1], p[n + 1] = rho[n], -u[n], p[n]
    sr = np.zeros(n + 2)
    su = np.zeros(n + 2)
    sp = np.zeros(n + 2)
    if order >= 2:
        for i in range(1, n + 1):
            sr[i] = _minmod(rho[i] - rho[i - 1], rho[i + 1] - rho[i])
            su[i] = _minmod(u[i] - u[i - 1], u[i + 1] - u[i])
            sp[i] = _minmod(p[i] - p[i - 1], p[i + 1] - p[i])
    f_front = 0.0
    f_rear = 0.0
    for i in range(n):
        dm[i] = src_m[i]
        dq[i] = 0.0
        de[i] = src_e[i]
    for f in range(n + 1):            # face f between extended cells f and f+1
        a, b = f, f + 1
        rl, ul, pl = rho[a] + 0.5 * sr[a], u[a] + 0.5 * su[a], p[a] + 0.5 * sp[a]
        rr, ur, pr = rho[b] - 0.5 * sr[b], u[b] - 0.5 * su[b], p[b] - 0.5 * sp[b]
        if f == 0 or f == n:
            fm, fq, fe = 0.0, (p[1] if f == 0 else p[n]), 0.0
        else:
            fm, fq, fe = _rusanov(rl, ul, pl, rr, ur, pr)
        if f == f_lo:
            f_front = area * fm
        if f == f_hi:
            f_rear = area * fm
        if a >= 1:                    # flux leaves real cell a-1
            dm[a - 1] -= area * fm
            dq[a - 1] -= fq / dx[a - 1]
            de[a - 1] -= area * fe
        if b <= n:                    # flux enters real cell b-1
            dm[b - 1] += area * fm
            dq[b - 1] += fq / dx[b - 1]
            de[b - 1] += area * fe
    for i in range(n):
        r_, uu = rho[i + 1], u[i + 1]
        re = max(r_ * abs(uu) * diam / MU_AIR_PA_S, 1.0)
        # Darcy factor max(laminar, Blasius); they cross at Re = 1190, so away from it only the larger one is
        # computed (the same value max() would return)
        if re < 1000.0:
            fd = 64.0 / re
        elif re > 1500.0:
            fd = 0.316 / math.sqrt(math.sqrt(re))
        else:
            fd = max(64.0 / re, 0.316 / math.sqrt(math.sqrt(re)))
        h = max(hmin, fd / 8.0 * r_ * abs(uu) * CP)
        de[i] += h * math.pi * diam * dx[i] * (wall_k - t[i])
        fr[i] = fd * abs(uu) / (2.0 * diam)
    return f_front, f_rear


@njit(cache=True)
def step(m, q, e, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi, src_m, src_e, dt):
    """One Heun (order 2) or Euler (order 1) step in place; returns the mass [kg] through faces ``f_lo``
    and ``f_hi`` during the step (towards the rear positive). Friction is applied semi-implicitly."""
    n = m.size
    dm1, dq1, de1, fr1 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    ff1, fb1 = rates(m, q, e, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi, src_m, src_e, dm1, dq1, de1, fr1)
    if order < 2:
        for i in range(n):
            m[i] += dt * dm1[i]
            q[i] = (q[i] + dt * dq1[i]) / (1.0 + dt * fr1[i])
            e[i] += dt * de1[i]
        return dt * ff1, dt * fb1
    m1, q1, e1 = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        m1[i] = m[i] + dt * dm1[i]
        q1[i] = (q[i] + dt * dq1[i]) / (1.0 + dt * fr1[i])
        e1[i] = e[i] + dt * de1[i]
    dm2, dq2, de2, fr2 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    ff2, fb2 = rates(m1, q1, e1, vol, pvol, dx, area, diam, hmin, wall_k, order, f_lo, f_hi, src_m, src_e, dm2, dq2, de2, fr2)
    for i in range(n):
        m[i] += 0.5 * dt * (dm1[i] + dm2[i])
        q[i] = (q[i] + 0.5 * dt * (dq1[i] + dq2[i])) / (1.0 + 0.5 * dt * (fr1[i] + fr2[i]))
        e[i] += 0.5 * dt * (de1[i] + de2[i])
    return 0.5 * dt * (ff1 + ff2), 0.5 * dt * (fb1 + fb2)
