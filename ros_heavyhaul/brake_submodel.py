"""One brake sub-model: a contiguous piece of the brake pipe with its wagons' control valves and the ports
(locomotive relay valves, EOT exhaust, tail charger) that fall inside it.

One round advances the sub-model by ``n_substeps`` integration steps with its inputs (the neighbours'
boundary cells, the port openings) held at their values from the end of the previous round.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .commands import Command, Handle
from . import kern_brake
from .control_valve import ControlValves
from .parameters import AMBIENT_K, ATMOSPHERE_ABS_PA, BrakeSystemParams, area_of
from .pipe import GhostState, PipeSegment
from .train import Consist, PipeLayout, SubmodelSpan


@dataclass
class Boundary:
    interface: int                 # between sub-model i and i+1
    pressure_pa: float             # absolute
    temperature_k: float
    velocity_m_s: float
    mass_flux_kg: float            # towards the rear, over the round
    pressure2_pa: float = 0.0      # the second cell from the interface (absolute), for the ghost's slope
    temperature2_k: float = 0.0
    velocity2_m_s: float = 0.0


@dataclass
class RelayValve:
    """A pressure-controlled valve at a pipe port (a DK-2 relay valve, the EOT exhaust, the tail charger).

    The device's node sets the target and the largest areas each round; the opening follows the pipe
    pressure at the port every integration step (proportional band above a dead band), so the fast
    feedback loop of the valve stays inside the sub-model's integrator. ``vent_area_m2`` is an
    unconditional exhaust (emergency).
    """

    target_gauge_pa: float = 0.0
    supply_pressure_pa: float = ATMOSPHERE_ABS_PA   # absolute
    supply_temperature_k: float = AMBIENT_K
    charge_area_m2: float = 0.0                     # Cd x area when fully open
    exhaust_area_m2: float = 0.0
    vent_area_m2: float = 0.0
    deadband_pa: float = 1e3
    full_open_pa: float = 20e3


@dataclass
class BrakeOutput:
    step: int
    submodel: int
    first_wagon: int
    brake_pipe_pa: np.ndarray             # gauge, at each wagon's tee
    aux_reservoir_pa: np.ndarray          # gauge
    brake_cylinder_pa: np.ndarray         # gauge
    brake_cylinder_max_pa: np.ndarray     # gauge
    brake_start_ns: np.ndarray
    release_start_ns: np.ndarray
    boundaries: list[Boundary] = field(default_factory=list)   # front interface first
    port_vehicle: list[int] = field(default_factory=list)      # 1-based
    port_pressure_pa: np.ndarray = field(default_factory=lambda: np.zeros(0))   # absolute
    port_temperature_k: np.ndarray = field(default_factory=lambda: np.zeros(0))
    air_mass_kg: float = 0.0
    air_mass_out_kg: float = 0.0


class BrakeSubmodel:
    def __init__(self, consist: Consist, layout: PipeLayout, span: SubmodelSpan, n_spans: int,
                 params: BrakeSystemParams, *, set_pressure_pa: float, threshold_pa: float, charged: bool = True):
        self.span = span
        self.n_spans = n_spans
        self.params = params
        self.threshold_pa = threshold_pa
        c0, c1 = span.cell_start, span.cell_stop
        pp = params.pipe
        wagon_v = [v for v in span.vehicles if consist.types[v].has_control_valve]
        self.tee_local = np.array([layout.tee_cell[v] - c0 for v in wagon_v], dtype=np.int64)
        side = np.zeros(c1 - c0)
        side[self.tee_local] += area_of(pp.branch_diameter_m) * pp.branch_length_m
        p0 = (set_pressure_pa if charged else 0.0) + ATMOSPHERE_ABS_PA
        self.pipe = PipeSegment(layout.dx_m[c0:c1], pp.inner_diameter_m, side, p0, AMBIENT_K,
                                wall_k=AMBIENT_K, h_min_w_m2k=pp.heat_transfer_min_w_m2k, order=pp.order)
        self.valves = ControlValves(len(wagon_v), params.valve, params.orifice, bp_abs_pa=p0, charged=charged)
        # ports: locomotive relay valves at their tee cell, EOT/charger at the last cell of the train
        self.port_vehicle: list[int] = []
        self.port_cell: list[int] = []
        for v in span.vehicles:
            if consist.types[v].kind == "locomotive":
                self.port_vehicle.append(v + 1)
                self.port_cell.append(int(layout.tee_cell[v]) - c0)
        last = consist.n_vehicles - 1
        if consist.eot and last in span.vehicles:
            self.port_vehicle.append(last + 1)
            self.port_cell.append(c1 - c0 - 1)
        self.relays: dict[int, list[RelayValve]] = {v: [] for v in self.port_vehicle}
        n = len(wagon_v)
        self.bc_max_pa = np.zeros(n)
        self.brake_start_ns = np.full(n, -1, dtype=np.int64)
        self.release_start_ns = np.full(n, -1, dtype=np.int64)
        self.application_ns: int | None = None
        self.release_ns: int | None = None
        self.bc_at_release_pa = np.zeros(n)
        self.port_mass_out_kg = 0.0
        # own mass flux through each interface face during the last round, towards the rear [kg]
        self.last_front_flux_kg = 0.0
        self.last_rear_flux_kg = 0.0

    # ------------------------------------------------------------------ inputs
    def reconcile(self, front_neighbour_flux_kg: float | None, rear_neighbour_flux_kg: float | None) -> None:
        """Exact mass conservation across the interfaces: both sides of an interface computed last round's
        face flux from their own (lagged) ghost data, so the two estimates differ slightly. Each side now
        moves its boundary cell to the mean of the two (the neighbour's estimate came in its BoundaryState),
        so what one sub-model sent is exactly what the other received, one round late. The cell keeps its
        temperature and velocity; the face ledgers take the correction, so each sub-model's held + out
        balance stays exact and the interface terms of two neighbours cancel."""
        pipe = self.pipe
        if front_neighbour_flux_kg is not None:
            mean = 0.5 * (self.last_front_flux_kg + front_neighbour_flux_kg)
            self._add_mass(0, mean - self.last_front_flux_kg)         # received `own`, should have received `mean`
            pipe.front_mass_out_kg -= mean - self.last_front_flux_kg
        if rear_neighbour_flux_kg is not None:
            mean = 0.5 * (self.last_rear_flux_kg + rear_neighbour_flux_kg)
            self._add_mass(pipe.n - 1, self.last_rear_flux_kg - mean)  # sent `own`, should have sent `mean`
            pipe.rear_mass_out_kg += mean - self.last_rear_flux_kg

    def _add_mass(self, cell: int, dm_kg: float) -> None:
        pipe = self.pipe
        scale = 1.0 + dm_kg / pipe.mass_kg[cell]
        pipe.mass_kg[cell] *= scale
        pipe.momentum[cell] *= scale
        pipe.energy_j[cell] *= scale
    def set_ghosts(self, front: GhostState | None, rear: GhostState | None) -> None:
        self.pipe.front, self.pipe.rear = front, rear

    def set_relays(self, vehicle: int, relays: list[RelayValve]) -> None:
        """The valves acting at the port of ``vehicle`` (1-based) this round; ignored if not held here."""
        if vehicle in self.relays:
            self.relays[vehicle] = list(relays)

    def _note_command(self, t_ns: int, command: Command) -> None:
        applying = command.handle in (Handle.SERVICE, Handle.EMERGENCY)
        if applying and self.application_ns is None:
            self.application_ns = t_ns
        if command.handle == Handle.RELEASE and self.application_ns is not None and self.release_ns is None:
            self.release_ns = t_ns
            self.bc_at_release_pa = self.valves.bc_gauge_pa.copy()

    # ------------------------------------------------------------------ stepping
    def relay_table(self) -> np.ndarray:
        rows = [(c, r.target_gauge_pa, r.supply_pressure_pa, r.supply_temperature_k, r.charge_area_m2,
                 r.exhaust_area_m2, r.vent_area_m2, r.deadband_pa, r.full_open_pa - r.deadband_pa)
                for v, c in zip(self.port_vehicle, self.port_cell) for r in self.relays[v]]
        return np.array(rows, dtype=np.float64).reshape(len(rows), 9)

    def advance_round(self, step: int, t_ns: int, dt_ns: int, n_substeps: int, command: Command) -> BrakeOutput:
        self._note_command(t_ns, command)
        dt_sub_ns = dt_ns // n_substeps
        pipe, valves = self.pipe, self.valves
        acc = np.zeros(4)
        kern_brake.brake_round(
            n_substeps, dt_sub_ns * 1e-9, t_ns, dt_sub_ns, *pipe.kernel_args(), self.tee_local,
            *valves.kernel_args(), self.relay_table(), self.params.orifice.linear_pressure_ratio,
            self.bc_max_pa, self.brake_start_ns, self.release_start_ns, self.application_ns is not None,
            self.release_ns is not None, self.bc_at_release_pa, self.threshold_pa, acc)
        valves.exhausted_kg += acc[0]
        self.port_mass_out_kg += acc[1]
        pipe.front_mass_out_kg += acc[2]
        pipe.rear_mass_out_kg += acc[3]
        self.last_front_flux_kg, self.last_rear_flux_kg = -acc[2], acc[3]
        return self.output(step, acc[2], acc[3])

    # ------------------------------------------------------------------ outputs
    def output(self, step: int, front_out_kg: float = 0.0, rear_out_kg: float = 0.0) -> BrakeOutput:
        rho, u, p, t = self.pipe.primitives()
        atm = ATMOSPHERE_ABS_PA
        boundaries = []
        if self.span.index > 1:
            k = min(1, p.size - 1)
            boundaries.append(Boundary(self.span.index - 1, float(p[0]), float(t[0]), float(u[0]), -front_out_kg,
                                       float(p[k]), float(t[k]), float(u[k])))
        if self.span.index < self.n_spans:
            k = max(p.size - 2, 0)
            boundaries.append(Boundary(self.span.index, float(p[-1]), float(t[-1]), float(u[-1]), rear_out_kg,
                                       float(p[k]), float(t[k]), float(u[k])))
        cells = np.array(self.port_cell, dtype=int)
        return BrakeOutput(
            step=step, submodel=self.span.index,
            first_wagon=self.span.wagons[0] if self.span.wagons else 0,
            brake_pipe_pa=p[self.tee_local] - atm, aux_reservoir_pa=self.valves.ar_gauge_pa,
            brake_cylinder_pa=self.valves.bc_gauge_pa, brake_cylinder_max_pa=self.bc_max_pa.copy(),
            brake_start_ns=self.brake_start_ns.copy(), release_start_ns=self.release_start_ns.copy(),
            boundaries=boundaries, port_vehicle=list(self.port_vehicle),
            port_pressure_pa=p[cells] if cells.size else np.zeros(0),
            port_temperature_k=t[cells] if cells.size else np.zeros(0),
            air_mass_kg=self.pipe.total_mass_kg() + self.valves.air_mass_kg(),
            air_mass_out_kg=self.valves.exhausted_kg + self.port_mass_out_kg
            + self.pipe.front_mass_out_kg + self.pipe.rear_mass_out_kg)
