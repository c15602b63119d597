"""The node graph of a scenario: which nodes, what each publishes and reads, who must have matched whom.

No ROS imports: the launcher, the nodes and the recorder all derive the graph from this plan.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .model import Model

RECORDER = "recorder"
COORDINATOR = "coordinator"


def brake_topic(j: int) -> str:
    """Full per-wagon states of sub-model j, published at the recording rate (and the first and last
    state): what the bag keeps."""
    return f"/brake/submodel_{j}/states"


def halo_topic(j: int) -> str:
    """Sub-model j's HaloState every round, for the sub-models whose halo covers its cells; not recorded."""
    return f"/brake/submodel_{j}/halo"


def cylinders_topic(j: int) -> str:
    """Sub-model j's cylinder pressures of a whole window (BrakeCylinders), for the dynamics; not recorded."""
    return f"/brake/submodel_{j}/cylinders"


LOCO_WINDOW = "/loco/window"       # LocoStates of a whole window, for brake sub-models and the dynamics
EOT_WINDOW = "/eot/window"         # EotStates of a whole window, for the brake sub-model(s) reaching the tail


@dataclass
class NodePlan:
    name: str
    module: str                                       # python -m <module>
    args: list[str] = field(default_factory=list)
    publishes: dict[str, str] = field(default_factory=dict)      # topic -> short type
    inputs: list[str] = field(default_factory=list)               # state topics read each round (lockstep)
    lockstep: bool = True                                         # acknowledges every window


def has_eot(model: Model) -> bool:
    return bool(model.consist.eot and model.brake_enabled)


def topics(model: Model) -> dict[str, str]:
    """Every topic of the run with its type."""
    out = {"/clock": "rosgraph_msgs/msg/Clock", "/lockstep/step": "Step", "/lockstep/done": "StepDone",
           "/lockstep/command": "DriverCommand", "/driver_command": "DriverCommand"}
    for j in range(1, model.n_submodels + 1):
        out[brake_topic(j)] = "BrakeStates"
        if model.n_submodels > 1:
            out[halo_topic(j)] = "HaloState"
        out[cylinders_topic(j)] = "BrakeCylinders"
    out["/loco/state"] = "LocoState"
    out[LOCO_WINDOW] = "LocoStates"
    if has_eot(model):
        out["/eot/state"] = "EotState"
        out[EOT_WINDOW] = "EotStates"
    out["/train/state"] = "TrainState"
    return out


# Lockstep traffic the bag does not keep: one StepDone per node and window carries nothing physical (the
# coordinator's per-node statistics go to coordinator.json); halo strips, window batches and cylinder
# batches repeat, in the lockstep's own form, what the recorded state topics hold.
def recorded_topics(model: Model) -> dict[str, str]:
    return {t: ty for t, ty in topics(model).items()
            if t != "/lockstep/done" and not t.endswith(("/halo", "/cylinders", "/window"))}


def decimated_publications(model: Model) -> set[str]:
    """State topics only the recorder reads: their publishers send only the states the bag keeps (the
    recorder's decimation, ``recording.Decimator``), not one per round."""
    out = {brake_topic(j) for j in range(1, model.n_submodels + 1)} | {"/train/state", "/loco/state"}
    return out | ({"/eot/state"} if has_eot(model) else set())


def plan(model: Model) -> list[NodePlan]:
    nodes: list[NodePlan] = []
    n = model.n_submodels
    for j in range(1, n + 1):
        inputs = [halo_topic(i) for i in model.halo_sources(j)]
        ports = model.ports_in_reach(j)
        if any(model.consist.types[v - 1].kind == "locomotive" for v in ports):
            inputs.append(LOCO_WINDOW)
        if has_eot(model) and model.consist.n_vehicles in ports:
            inputs.append(EOT_WINDOW)
        pubs = {brake_topic(j): "BrakeStates", cylinders_topic(j): "BrakeCylinders"}
        if n > 1:
            pubs[halo_topic(j)] = "HaloState"
        nodes.append(NodePlan(f"brake_{j}", "nodes.brake_submodel_node", ["--index", str(j)], pubs, inputs))
    nodes.append(NodePlan("loco_valves", "nodes.loco_valves_node", [],
                          {"/loco/state": "LocoState", LOCO_WINDOW: "LocoStates"}, []))
    if has_eot(model):
        nodes.append(NodePlan("eot", "nodes.eot_node", [], {"/eot/state": "EotState", EOT_WINDOW: "EotStates"}, []))
    nodes.append(NodePlan("dynamics", "nodes.dynamics_node", [], {"/train/state": "TrainState"},
                          [cylinders_topic(j) for j in range(1, n + 1)] + [LOCO_WINDOW]))
    return nodes


def expected_subscribers(model: Model) -> dict[str, int]:
    """How many subscriptions each topic must have matched before round 0 (the recorder counts)."""
    counts = {t: int(t in recorded_topics(model)) for t in topics(model)}   # the recorder reads what it records
    for node in plan(model):
        for t in node.inputs:
            counts[t] += 1
    counts["/lockstep/step"] += len(plan(model))
    counts["/lockstep/done"] += 1                               # the coordinator
    counts["/driver_command"] += 1
    return counts


def lockstep_names(model: Model) -> list[str]:
    return [p.name for p in plan(model)]
