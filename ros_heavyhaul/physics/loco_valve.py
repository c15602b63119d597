"""DK-2 locomotive brake valves of the lead and remote locomotives: handle logic and equalizing reservoir.

The DK-2's relay valve makes the brake pipe follow the equalizing reservoir (ER). This model owns the
handle, the radio lag of the remote locomotive and the ER (discharged at the service rate in service,
recharged in release through its feed from the main reservoir, stopping at the set pressure); it hands the
relay valve's set point and port sizes to the brake sub-model that holds the locomotive's pipe, which
integrates the relay valve against its own pipe pressure every integration step, with the locomotive's
main reservoir and compressors (``relay_valve.RelayValve``, ``brake_submodel.MainReservoirs``): a relay valve fed back
through a lagged exchange would chatter.

Assumption [A]: as on Chinese freight practice with the DK-2, the supply (main-reservoir cut-off valve)
is open only in RELEASE; in SERVICE and LAP the relay valve only exhausts (no pipe maintaining, which
would recharge the pipe after the local quick-service drops and release the front wagons); in EMERGENCY
the pipe is vented through the emergency port. Whether the DK-2 maintains the pipe in its holding position was
not found (the DK-1's main-reservoir cut-off valve makes both possible by design, docs/equipment_leads.md 6):
``LocoValveParams.maintain_pipe_in_hold`` opens the supply in LAP, and in SERVICE once the equalizing reservoir
has reached its reduction, so that the relay valve holds the pipe at the equalizing reservoir against leakage.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ros_heavyhaul.physics.relay_valve import RelayValve
from ros_heavyhaul.physics.commands import Command, DelayLine, Handle
from ros_heavyhaul.physics.kern_gas import orifice
from ros_heavyhaul.physics.constants import R_AIR_J_KGK
from ros_heavyhaul.physics.parameters import AmbientParams, LocoValveParams, OrificeParams, area_of


@dataclass
class LocoValveOutput:
    vehicle: list[int]                       # 1-based vehicle numbers
    equalizing_reservoir_pa: np.ndarray      # gauge: the relay valve's set point
    charge_area_m2: np.ndarray               # Cd x area of the relay valve's supply port when fully open
    exhaust_area_m2: np.ndarray              # Cd x area of its exhaust port when fully open
    vent_area_m2: np.ndarray                 # emergency vent (unconditional)
    handle: list[int]
    traction_demand: np.ndarray
    electric_brake_demand: np.ndarray

    def relay(self, i: int, deadband_pa: float, full_open_pa: float) -> RelayValve:
        return RelayValve(
            target_gauge_pa=float(self.equalizing_reservoir_pa[i]),
            charge_area_m2=float(self.charge_area_m2[i]), exhaust_area_m2=float(self.exhaust_area_m2[i]),
            vent_area_m2=float(self.vent_area_m2[i]), deadband_pa=deadband_pa, full_open_pa=full_open_pa)


class LocoBrakeValves:
    def __init__(self, vehicles: list[int], lags_ns: list[int], lp: LocoValveParams, op: OrificeParams, *,
                 set_pressure_pa: float, demand_rate_per_s: float, ambient: AmbientParams = AmbientParams(),
                 cut_electric_brake_in_emergency: bool = False):
        """``cut_electric_brake_in_emergency``: the handle in emergency ends the electric brake at once
        (``LocoBrakeParams.emergency_cuts_electric_brake``)."""
        self.vehicles = list(vehicles)
        self.lp = lp
        self.ambient = ambient
        self.cd = op.discharge_coefficient
        self.lin = op.linear_pressure_ratio
        self.set_pa = set_pressure_pa
        self.cut_eb = cut_electric_brake_in_emergency
        self.demand_rate = demand_rate_per_s
        self.lines = [DelayLine(lag, Command()) for lag in lags_ns]
        n = len(vehicles)
        self.er_pa = np.full(n, set_pressure_pa)        # gauge
        self.trac = np.zeros(n)
        self.eb = np.zeros(n)
        # Cd x area of the ports, computed once (a round asks for them for every locomotive)
        self._vent_m2 = self.cd * area_of(lp.emergency_vent_d_m)
        self._charge_m2 = self.cd * area_of(lp.relay_charge_d_m)
        self._exhaust_m2 = self.cd * area_of(lp.relay_exhaust_d_m)
        self._er_feed_m2 = self.cd * area_of(lp.er_charge_d_m)

    def _er_charge_rate_pa_s(self, er_gauge_pa: float) -> float:
        """Rate at which the equalizing reservoir charges through its feed from the main reservoir (isothermal)."""
        lp = self.lp
        atm, t_k = self.ambient.pressure_abs_pa, self.ambient.temperature_k
        mass_flow = orifice(lp.main_reservoir_gauge_pa + atm, t_k, er_gauge_pa + atm, t_k, self._er_feed_m2, self.lin)
        return max(mass_flow, 0.0) * R_AIR_J_KGK * t_k / lp.equalizing_reservoir_m3

    def _reduction(self, cmd: Command) -> float:
        """The reduction a handle position holds [Pa]: the DK-2's service zone spans the minimum (50 kPa) to the
        full service reduction (170 kPa); in lap, whatever the equalizing reservoir holds (0 here)."""
        lp = self.lp
        if cmd.handle != Handle.SERVICE:
            return 0.0
        return min(max(cmd.reduction_pa, lp.min_reduction_pa), lp.full_service_reduction_pa)

    def step(self, t_ns: int, dt_s: float, command: Command) -> LocoValveOutput:
        """Advance over one round from t_ns with the lead's command in force."""
        lp = self.lp
        n = len(self.vehicles)
        handles = []
        charge, exhaust, vent = np.zeros(n), np.zeros(n), np.zeros(n)
        for i, line in enumerate(self.lines):
            line.push(t_ns, command)
            cmd = line.at(t_ns)
            handles.append(int(cmd.handle))
            er = self.er_pa[i]
            if cmd.handle == Handle.RELEASE:     # charged up to the set pressure (there, nothing to compute)
                er = min(self.set_pa, er + self._er_charge_rate_pa_s(er) * dt_s) if er < self.set_pa else self.set_pa
            elif cmd.handle == Handle.SERVICE:
                target = self.set_pa - self._reduction(cmd)
                er = max(target, er - lp.service_rate_pa_s * dt_s) if er > target else er
            elif cmd.handle == Handle.EMERGENCY:
                er = 0.0
            self.er_pa[i] = er
            if cmd.handle == Handle.EMERGENCY:
                vent[i] = self._vent_m2
            elif cmd.handle == Handle.RELEASE or (lp.maintain_pipe_in_hold and cmd.handle in (Handle.LAP, Handle.SERVICE)
                                                  and er <= self.set_pa - self._reduction(cmd)):
                charge[i] = self._charge_m2
            exhaust[i] = self._exhaust_m2
            # traction / electric brake demands follow the command at a limited rate (notch lag)
            step = self.demand_rate * dt_s     # min/max of Python floats: np.clip's value, at a tenth of its cost
            self.trac[i] += min(max(cmd.traction_demand - float(self.trac[i]), -step), step)
            self.eb[i] += min(max(cmd.electric_brake_demand - float(self.eb[i]), -step), step)
            if self.cut_eb and cmd.handle == Handle.EMERGENCY:
                self.eb[i] = 0.0
        return LocoValveOutput(
            vehicle=self.vehicles, equalizing_reservoir_pa=self.er_pa.copy(), charge_area_m2=charge, exhaust_area_m2=exhaust,
            vent_area_m2=vent, handle=handles,
            traction_demand=self.trac.copy(), electric_brake_demand=self.eb.copy())
