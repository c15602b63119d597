"""Compressible orifice flow and lumped chambers (ideal gas, mass + energy)."""

from __future__ import annotations

import numpy as np

from .parameters import (
    CP_AIR_J_KGK,
    CV_AIR_J_KGK,
    GAMMA_AIR,
    R_AIR_J_KGK,
)

_G = GAMMA_AIR
_CRIT_RATIO = (2.0 / (_G + 1.0)) ** (_G / (_G - 1.0))          # 0.528
_CHOKED_COEF = np.sqrt(_G / R_AIR_J_KGK) * (2.0 / (_G + 1.0)) ** ((_G + 1.0) / (2.0 * (_G - 1.0)))
_SUB_COEF = np.sqrt(2.0 * _G / (R_AIR_J_KGK * (_G - 1.0)))


def _flux_function(ratio: np.ndarray) -> np.ndarray:
    """Mass flux per unit (Cd A p_up / sqrt(T_up)) as a function of p_down/p_up in (0, 1]."""
    r = np.clip(ratio, _CRIT_RATIO, 1.0)
    sub = _SUB_COEF * np.sqrt(np.maximum(r ** (2.0 / _G) - r ** ((_G + 1.0) / _G), 0.0))
    return np.where(ratio <= _CRIT_RATIO, _CHOKED_COEF, sub)


def orifice_mass_flow(p_a_pa, t_a_k, p_b_pa, t_b_k, cd_area_m2, linear_ratio: float = 0.995):
    """Mass flow [kg/s] through an orifice from side a to side b (negative when b -> a).

    Standard compressible nozzle law (ISO 6358 form with critical ratio 0.528): choked below the critical
    pressure ratio, subsonic above. The subsonic law has an infinite slope at equal pressures; above
    ``linear_ratio`` the flow is made linear in the pressure difference (continuous at the joint), which is
    the laminar limit of a real orifice and keeps explicit integration of small volumes stable.
    Pressures absolute [Pa], temperatures [K], ``cd_area_m2`` = discharge coefficient x area.
    """
    p_a = np.asarray(p_a_pa, dtype=float)
    p_b = np.asarray(p_b_pa, dtype=float)
    forward = p_a >= p_b
    p_up = np.where(forward, p_a, p_b)
    p_dn = np.where(forward, p_b, p_a)
    t_up = np.where(forward, t_a_k, t_b_k)
    ratio = p_dn / p_up
    scale = cd_area_m2 * p_up / np.sqrt(t_up)
    psi = _flux_function(ratio)
    psi_lin = _flux_function(np.asarray(linear_ratio)) * (1.0 - ratio) / (1.0 - linear_ratio)
    psi = np.where(ratio > linear_ratio, psi_lin, psi)
    flow = scale * psi
    return np.where(forward, flow, -flow)


def upstream_temperature(flow_kg_s, t_a_k, t_b_k):
    """Temperature of the air carried by ``flow`` (a -> b positive)."""
    return np.where(flow_kg_s >= 0.0, t_a_k, t_b_k)


class Chambers:
    """A set of rigid or variable-volume chambers, each with mass and internal energy (vectorised).

    State: mass [kg] and internal energy [J]; pressure follows from p V = m R T, U = m cv T.
    ``add_flow`` accumulates mass and enthalpy flows for the current step; ``advance`` applies them
    (explicit Euler) together with a Newtonian heat exchange towards the wall temperature and the
    boundary work -p dV of a moving piston.
    """

    def __init__(self, volume_m3: np.ndarray, pressure_abs_pa: np.ndarray, temperature_k: np.ndarray):
        self.volume_m3 = np.array(volume_m3, dtype=float)
        t = np.broadcast_to(temperature_k, self.volume_m3.shape).astype(float)
        p = np.broadcast_to(pressure_abs_pa, self.volume_m3.shape).astype(float)
        self.mass_kg = p * self.volume_m3 / (R_AIR_J_KGK * t)
        self.energy_j = self.mass_kg * CV_AIR_J_KGK * t
        self._dm = np.zeros_like(self.volume_m3)
        self._de = np.zeros_like(self.volume_m3)

    @property
    def temperature_k(self) -> np.ndarray:
        return self.energy_j / (self.mass_kg * CV_AIR_J_KGK)

    @property
    def pressure_abs_pa(self) -> np.ndarray:
        return (_G - 1.0) * self.energy_j / self.volume_m3

    def add_inflow(self, flow_kg_s: np.ndarray, t_in_k: np.ndarray) -> None:
        """Flow into the chambers (negative = out); the enthalpy carried is that of the upstream side."""
        t_self = self.temperature_k
        t_carried = np.where(flow_kg_s >= 0.0, t_in_k, t_self)
        self._dm += flow_kg_s
        self._de += flow_kg_s * CP_AIR_J_KGK * t_carried

    def advance(self, dt_s: float, wall_k: float, thermal_tau_s: float, new_volume_m3=None) -> None:
        if new_volume_m3 is not None:
            p = self.pressure_abs_pa
            self.energy_j -= p * (new_volume_m3 - self.volume_m3)
            self.volume_m3 = new_volume_m3
        self.mass_kg += self._dm * dt_s
        self.energy_j += self._de * dt_s
        # Newtonian cooling towards the wall; implicit in the relaxation so any tau is stable
        target = self.mass_kg * CV_AIR_J_KGK * wall_k
        self.energy_j += (target - self.energy_j) * (dt_s / (thermal_tau_s + dt_s))
        np.maximum(self.mass_kg, 1e-12, out=self.mass_kg)
        self._dm[:] = 0.0
        self._de[:] = 0.0
