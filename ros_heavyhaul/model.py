"""Build the physics components of a scenario (the same objects the nodes and the in-process run step)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .brake_submodel import BrakeSubmodel
from .commands import Command, Handle
from .draft_gear import Connections, GearCurve
from .dynamics import AirBrakeLaw, DavisResistance, TractionLaw, TrainDynamics
from .eot import EotDevice
from .loco_valve import LocoBrakeValves
from .parameters import (
    C80,
    HXD1,
    BrakeSystemParams,
    DraftGearParams,
    LocoTractionParams,
    PipeParams,
    ResistanceParams,
    WagonBrakeRigging,
)
from .track import Curve, Track
from .train import Consist, PipeLayout, SubmodelSpan, split_submodels

VEHICLE_TYPES = {"HXD1": HXD1, "C80": C80}


def s_to_ns(t_s: float) -> int:
    return int(round(t_s * 1e9))


@dataclass(frozen=True)
class Timing:
    dt_ns: int                 # exchange (round) step
    brake_substeps: int
    dynamics_substeps: int
    n_rounds: int

    @classmethod
    def from_scenario(cls, sc: dict) -> "Timing":
        sch = sc["schedule"]
        dt_ns = s_to_ns(sch["exchange_step_ms"] * 1e-3)
        out = {}
        for key in ("brake_substep_ms", "dynamics_substep_ms"):
            sub_ns = s_to_ns(sch[key] * 1e-3)
            if sub_ns <= 0 or dt_ns % sub_ns:
                raise ValueError(f"{sc['_file']}: schedule.{key} ({sch[key]} ms) must divide "
                                 f"schedule.exchange_step_ms ({sch['exchange_step_ms']} ms)")
            out[key] = dt_ns // sub_ns
        n_rounds = int(round(s_to_ns(sc["duration_s"]) / dt_ns))
        return cls(dt_ns, out["brake_substep_ms"], out["dynamics_substep_ms"], max(n_rounds, 1))


@dataclass(frozen=True)
class Script:
    """Scripted driver commands: (issue time [ns], command), in time order."""

    entries: tuple[tuple[int, Command], ...] = ()

    @classmethod
    def from_scenario(cls, sc: dict) -> "Script":
        entries = []
        for c in sc["commands"]["script"]:
            cmd = Command(Handle.parse(c["handle"]), c["reduction_kpa"] * 1e3, c["traction"], c["electric_brake"])
            entries.append((s_to_ns(c["t_s"]), cmd))
        return cls(tuple(entries))

    def at(self, t_ns: int, default: Command) -> Command:
        cmd = default
        for t_issue, c in self.entries:
            if t_issue <= t_ns:
                cmd = c
        return cmd


@dataclass
class Model:
    scenario: dict
    consist: Consist
    layout: PipeLayout
    spans: list[SubmodelSpan]
    timing: Timing
    script: Script
    brake_params: BrakeSystemParams
    set_pressure_pa: float
    brake_enabled: bool
    names: list[str] = field(default_factory=list)

    # ------------------------------------------------------------------ factories
    def make_brake(self, index: int) -> BrakeSubmodel:
        b = self.scenario["brake"]
        return BrakeSubmodel(self.consist, self.layout, self.spans[index - 1], len(self.spans), self.brake_params,
                             set_pressure_pa=self.set_pressure_pa, threshold_pa=b["threshold_kpa"] * 1e3,
                             charged=b["charged"])

    def make_loco(self) -> LocoBrakeValves:
        b = self.scenario["brake"]
        locos = [v + 1 for v in self.consist.loco_vehicles]
        lags = [0] + [s_to_ns(b["remote_lag_s"])] * (len(locos) - 1)
        bp = self.brake_params
        return LocoBrakeValves(locos, lags, bp.loco_valve, bp.orifice, set_pressure_pa=self.set_pressure_pa,
                               demand_rate_per_s=LocoTractionParams().demand_rate_per_s)

    def make_eot(self) -> EotDevice | None:
        if not self.consist.eot:
            return None
        b = self.scenario["brake"]
        bp = self.brake_params
        return EotDevice(self.consist.n_vehicles, s_to_ns(b["eot_delay_s"]), b["tail_charger"], bp.eot, bp.orifice,
                         set_pressure_pa=self.set_pressure_pa, charger_delay_ns=s_to_ns(b["charger_delay_s"]))

    def make_dynamics(self) -> TrainDynamics:
        sc = self.scenario
        dg = DraftGearParams()
        curve = GearCurve.power_law(preload_n=dg.preload_n, max_force_n=dg.max_force_n, travel_m=dg.travel_m,
                                    unloading_ratio=dg.unloading_ratio, lock_stiffness_n_m=dg.lock_stiffness_n_m)
        n = self.consist.n_vehicles
        conn = Connections(np.full(n - 1, dg.slack_m), curve, gears=dg.gears_per_connection,
                           transition_stiffness_n_m=dg.transition_stiffness_n_m, damping_n_s_m=dg.damping_n_s_m)
        rp = ResistanceParams()
        is_loco = np.array([k == "locomotive" for k in self.consist.kinds])
        res = DavisResistance(np.where(is_loco, rp.loco_a, rp.wagon_a), np.where(is_loco, rp.loco_b, rp.wagon_b),
                              np.where(is_loco, rp.loco_c, rp.wagon_c))
        tk = sc["track"]
        curves = ()
        if tk["curve_radius_m"] > 0:
            curves = (Curve(-1e9, tk["curve_radius_m"], 1e-3, 2e9),)
        track = Track(np.array([-1e12]), np.array([tk["grade_permille"] / 10.0]), curves)
        tp = LocoTractionParams()
        traction = TractionLaw(tp.max_traction_n, tp.traction_power_w, tp.max_electric_brake_n, tp.electric_brake_power_w)
        rig = WagonBrakeRigging()
        vp = self.brake_params.valve
        brake_law = AirBrakeLaw(vp.bc_area_m2, vp.bc_release_spring_preload_n + vp.bc_release_spring_n_m * vp.bc_stroke_m,
                                rig.rigging_ratio, rig.efficiency, rig.mu_k, rig.mu_a, rig.mu_b)
        return TrainDynamics(self.consist.mass_kg, self.consist.length_m, conn, track, res,
                             front_position_m=sc["train"]["front_position_m"],
                             speed_m_s=sc["train"]["initial_speed_kmh"] / 3.6,
                             loco_index=self.consist.loco_vehicles, traction=traction,
                             brake_law=brake_law if self.brake_enabled else None,
                             wagon_index=self.consist.wagon_vehicles)

    # ------------------------------------------------------------------ graph layout
    @property
    def n_submodels(self) -> int:
        return len(self.spans) if self.brake_enabled else 0

    def node_names(self) -> list[str]:
        names = [f"brake_{i}" for i in range(1, self.n_submodels + 1)]
        names.append("loco_valves")
        if self.consist.eot and self.brake_enabled:
            names.append("eot")
        names.append("dynamics")
        return names

    def submodel_of_vehicle(self, vehicle: int) -> int:
        """1-based sub-model holding the pipe of a 1-based vehicle."""
        for s in self.spans:
            if vehicle - 1 in s.vehicles:
                return s.index
        raise KeyError(vehicle)


def build_model(sc: dict) -> Model:
    types = []
    for item in sc["train"]["formation"]:
        types.extend([VEHICLE_TYPES[item["vehicle"]]] * item["count"])
    consist = Consist(tuple(types), eot=sc["train"]["eot"])
    if not consist.loco_vehicles or consist.loco_vehicles[0] != 0:
        raise ValueError(f"{sc['_file']}: train.formation must start with a locomotive (vehicle 1 = lead)")
    bp = BrakeSystemParams(pipe=replace(PipeParams(), cell_target_m=sc["brake"]["cell_m"]))
    layout = PipeLayout.build(consist, bp.pipe.cell_target_m)
    n_sub = sc["brake"]["submodels"]
    n_wagons = len(consist.wagon_vehicles)
    if sc["brake"]["enabled"] and not 1 <= n_sub <= max(n_wagons, 1):
        raise ValueError(f"{sc['_file']}: brake.submodels = {n_sub} must be between 1 and the {n_wagons} wagons")
    spans = split_submodels(consist, layout, n_sub) if sc["brake"]["enabled"] and n_wagons else []
    model = Model(sc, consist, layout, spans, Timing.from_scenario(sc), Script.from_scenario(sc), bp,
                  sc["brake"]["set_pressure_kpa"] * 1e3, bool(sc["brake"]["enabled"] and n_wagons))
    from .graph_plan import topics
    known = topics(model)
    for topic in sc["recording"]["topic_rates_hz"]:
        if topic not in known:
            raise ValueError(f"{sc['_file']}: recording.topic_rates_hz.{topic}: no such topic in this run "
                             f"(topics: {', '.join(known)})")
    return model
