"""1-D compressible flow in a brake-pipe segment: finite volumes for mass, momentum and energy.

Equations (per unit pipe length, area A, hydraulic diameter D):

    d(rho A)/dt   + d(rho u A)/dx          = s_m            side flows (valves, ports)
    d(rho u A)/dt + d((rho u^2 + p) A)/dx  = -A f rho u|u| / (2 D)
    d(e A)/dt     + d(u (e + p) A)/dx      = s_e + h pi D (T_w - T)

with e = rho (cv T + u^2/2), Darcy friction f = max(64/Re, 0.316 Re^-1/4) and the Reynolds analogy
h = max(h_min, f/8 rho |u| cp). Side volumes (tee branches) add capacity to a cell's mass and energy
but carry no momentum. Scheme: Rusanov (local Lax-Friedrichs) face fluxes, optional MUSCL minmod
reconstruction of (rho, u, p) with Heun (RK2) time stepping; friction is applied semi-implicitly.
Each end has a ghost cell: a closed end cock (mirror) or a neighbour's state (sub-model coupling).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import CP_AIR_J_KGK, CV_AIR_J_KGK, GAMMA_AIR, MU_AIR_PA_S, R_AIR_J_KGK

_G = GAMMA_AIR


@dataclass
class GhostState:
    """Primitive state of a ghost cell. ``None`` for a closed end."""

    pressure_abs_pa: float
    temperature_k: float
    velocity_m_s: float


def _minmod(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.where(a * b > 0.0, np.sign(a) * np.minimum(np.abs(a), np.abs(b)), 0.0)


class PipeSegment:
    """A contiguous run of brake-pipe cells."""

    def __init__(self, dx_m: np.ndarray, diameter_m: float, side_volume_m3: np.ndarray,
                 pressure_abs_pa: float, temperature_k: float, *, wall_k: float,
                 h_min_w_m2k: float, order: int = 2):
        self.dx_m = np.asarray(dx_m, dtype=float)
        self.n = self.dx_m.size
        self.diameter_m = diameter_m
        self.area_m2 = np.pi / 4.0 * diameter_m ** 2
        self.pipe_volume_m3 = self.area_m2 * self.dx_m
        self.volume_m3 = self.pipe_volume_m3 + np.asarray(side_volume_m3, dtype=float)
        self.wall_k = wall_k
        self.h_min = h_min_w_m2k
        self.order = order
        rho = pressure_abs_pa / (R_AIR_J_KGK * temperature_k)
        self.mass_kg = np.full(self.n, rho) * self.volume_m3
        self.momentum = np.zeros(self.n)             # rho u [kg/(m^2 s)], in the pipe part of the cell
        self.energy_j = self.mass_kg * CV_AIR_J_KGK * temperature_k
        self.front: GhostState | None = None          # None = closed end cock
        self.rear: GhostState | None = None
        self.front_mass_out_kg = 0.0                  # air that left through the front face (towards the front)
        self.rear_mass_out_kg = 0.0                   # air that left through the rear face (towards the rear)

    # ------------------------------------------------------------------ state
    def primitives(self, mass=None, momentum=None, energy=None):
        mass = self.mass_kg if mass is None else mass
        momentum = self.momentum if momentum is None else momentum
        energy = self.energy_j if energy is None else energy
        rho = mass / self.volume_m3
        u = momentum / rho
        internal = energy - 0.5 * rho * u * u * self.pipe_volume_m3
        t = internal / (mass * CV_AIR_J_KGK)
        p = rho * R_AIR_J_KGK * t
        return rho, u, p, t

    @property
    def pressure_abs_pa(self) -> np.ndarray:
        return self.primitives()[2]

    @property
    def temperature_k(self) -> np.ndarray:
        return self.primitives()[3]

    def total_mass_kg(self) -> float:
        return float(self.mass_kg.sum())

    # ------------------------------------------------------------------ fluxes
    @staticmethod
    def _ghost(state: GhostState | None, rho0, u0, p0):
        if state is None:                                  # closed end: mirror
            return rho0, -u0, p0
        rho = state.pressure_abs_pa / (R_AIR_J_KGK * state.temperature_k)
        return rho, state.velocity_m_s, state.pressure_abs_pa

    def _face_fluxes(self, rho, u, p):
        gf = self._ghost(self.front, rho[0], u[0], p[0])
        gr = self._ghost(self.rear, rho[-1], u[-1], p[-1])
        rho_e = np.concatenate(([gf[0]], rho, [gr[0]]))
        u_e = np.concatenate(([gf[1]], u, [gr[1]]))
        p_e = np.concatenate(([gf[2]], p, [gr[2]]))
        if self.order >= 2:
            # slopes in the real cells from both neighbours; ghost cells stay first order
            slopes = []
            for q in (rho_e, u_e, p_e):
                s = np.zeros_like(q)
                s[1:-1] = _minmod(q[1:-1] - q[:-2], q[2:] - q[1:-1])
                slopes.append(s)
            left = [q[:-1] + 0.5 * s[:-1] for q, s in zip((rho_e, u_e, p_e), slopes)]
            right = [q[1:] - 0.5 * s[1:] for q, s in zip((rho_e, u_e, p_e), slopes)]
        else:
            left = [rho_e[:-1], u_e[:-1], p_e[:-1]]
            right = [rho_e[1:], u_e[1:], p_e[1:]]
        rl, ul, pl = left
        rr, ur, pr = right
        el = pl / (_G - 1.0) + 0.5 * rl * ul * ul
        er = pr / (_G - 1.0) + 0.5 * rr * ur * ur
        smax = np.maximum(np.abs(ul) + np.sqrt(_G * pl / rl), np.abs(ur) + np.sqrt(_G * pr / rr))
        f_m = 0.5 * (rl * ul + rr * ur) - 0.5 * smax * (rr - rl)
        f_q = 0.5 * (rl * ul * ul + pl + rr * ur * ur + pr) - 0.5 * smax * (rr * ur - rl * ul)
        f_e = 0.5 * (ul * (el + pl) + ur * (er + pr)) - 0.5 * smax * (er - el)
        # a closed end cock carries no mass or energy, only the pressure force
        if self.front is None:
            f_m[0], f_e[0], f_q[0] = 0.0, 0.0, p[0]
        if self.rear is None:
            f_m[-1], f_e[-1], f_q[-1] = 0.0, 0.0, p[-1]
        return f_m, f_q, f_e                      # n + 1 faces, per unit area

    def _rates(self, mass, momentum, energy, src_m, src_e):
        rho, u, p, t = self.primitives(mass, momentum, energy)
        f_m, f_q, f_e = self._face_fluxes(rho, u, p)
        a = self.area_m2
        dm = a * (f_m[:-1] - f_m[1:]) + src_m
        dq = (f_q[:-1] - f_q[1:]) / self.dx_m
        # wall heat transfer (Reynolds analogy with a natural-convection floor)
        re = np.maximum(rho * np.abs(u) * self.diameter_m / MU_AIR_PA_S, 1.0)
        f_darcy = np.maximum(64.0 / re, 0.316 * re ** -0.25)
        h = np.maximum(self.h_min, f_darcy / 8.0 * rho * np.abs(u) * CP_AIR_J_KGK)
        heat = h * np.pi * self.diameter_m * self.dx_m * (self.wall_k - t)
        de = a * (f_e[:-1] - f_e[1:]) + src_e + heat
        fric_rate = f_darcy * np.abs(u) / (2.0 * self.diameter_m)
        return dm, dq, de, fric_rate, a * f_m[0], a * f_m[-1]

    def advance(self, dt_s: float, src_mass_kg_s: np.ndarray, src_energy_w: np.ndarray) -> None:
        """One time step with side sources held constant over the step."""
        m0, q0, e0 = self.mass_kg, self.momentum, self.energy_j
        dm1, dq1, de1, fr1, ff1, fr_1 = self._rates(m0, q0, e0, src_mass_kg_s, src_energy_w)
        if self.order >= 2:
            m1 = m0 + dt_s * dm1
            q1 = (q0 + dt_s * dq1) / (1.0 + dt_s * fr1)
            e1 = e0 + dt_s * de1
            dm2, dq2, de2, fr2, ff2, fr_2 = self._rates(m1, q1, e1, src_mass_kg_s, src_energy_w)
            self.mass_kg = m0 + 0.5 * dt_s * (dm1 + dm2)
            self.momentum = (q0 + 0.5 * dt_s * (dq1 + dq2)) / (1.0 + 0.5 * dt_s * (fr1 + fr2))
            self.energy_j = e0 + 0.5 * dt_s * (de1 + de2)
            front_flux, rear_flux = 0.5 * (ff1 + ff2), 0.5 * (fr_1 + fr_2)
        else:
            self.mass_kg = m0 + dt_s * dm1
            self.momentum = (q0 + dt_s * dq1) / (1.0 + dt_s * fr1)
            self.energy_j = e0 + dt_s * de1
            front_flux, rear_flux = ff1, fr_1
        # friction turns kinetic into internal energy: total energy is unchanged by it (wall at rest)
        self.front_mass_out_kg -= dt_s * front_flux
        self.rear_mass_out_kg += dt_s * rear_flux
