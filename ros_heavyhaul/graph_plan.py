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


def exchange_topic(j: int) -> str:
    """The same BrakeStates every round, for the lockstep readers (neighbours, dynamics); not recorded."""
    return f"/brake/submodel_{j}/exchange"


@dataclass
class NodePlan:
    name: str
    module: str                                       # python -m <module>
    args: list[str] = field(default_factory=list)
    publishes: dict[str, str] = field(default_factory=dict)      # topic -> short type
    inputs: list[str] = field(default_factory=list)               # state topics read each round (lockstep)
    lockstep: bool = True                                         # acknowledges every round


def topics(model: Model) -> dict[str, str]:
    """Every topic of the run with its type (what the recorder records)."""
    out = {"/clock": "rosgraph_msgs/msg/Clock", "/lockstep/step": "Step", "/lockstep/done": "StepDone",
           "/lockstep/command": "DriverCommand", "/driver_command": "DriverCommand"}
    for j in range(1, model.n_submodels + 1):
        out[brake_topic(j)] = "BrakeStates"
        out[exchange_topic(j)] = "BrakeStates"
    out["/loco/state"] = "LocoState"
    if model.consist.eot and model.brake_enabled:
        out["/eot/state"] = "EotState"
    out["/train/state"] = "TrainState"
    return out


# Lockstep traffic the bag does not keep: one StepDone per node and round costs the recorder a callback each
# (11 a round in the full graph) and carries nothing physical; the coordinator's per-node statistics go to
# the run directory's coordinator.json (and the launcher's result) instead.
NOT_RECORDED = ("/lockstep/done",)


def recorded_topics(model: Model) -> dict[str, str]:
    return {t: ty for t, ty in topics(model).items() if t not in NOT_RECORDED and not t.endswith("/exchange")}


def decimated_publications(model: Model) -> set[str]:
    """State topics only the recorder reads: their publishers send only the states the bag keeps (the
    recorder's decimation, ``recording.Decimator``), not one per round."""
    return {brake_topic(j) for j in range(1, model.n_submodels + 1)} | {"/train/state"}


def plan(model: Model) -> list[NodePlan]:
    nodes: list[NodePlan] = []
    n = model.n_submodels
    tail_sub = model.submodel_of_vehicle(model.consist.n_vehicles) if n else 0
    loco_subs = {model.submodel_of_vehicle(v + 1) for v in model.consist.loco_vehicles} if n else set()
    has_eot = model.consist.eot and model.brake_enabled
    for j in range(1, n + 1):
        inputs = [exchange_topic(i) for i in (j - 1, j + 1) if 1 <= i <= n]
        if j in loco_subs:
            inputs.append("/loco/state")
        if has_eot and j == tail_sub:
            inputs.append("/eot/state")
        nodes.append(NodePlan(f"brake_{j}", "nodes.brake_submodel_node", ["--index", str(j)],
                              {brake_topic(j): "BrakeStates", exchange_topic(j): "BrakeStates"}, inputs))
    nodes.append(NodePlan("loco_valves", "nodes.loco_valves_node", [], {"/loco/state": "LocoState"}, []))
    if has_eot:
        nodes.append(NodePlan("eot", "nodes.eot_node", [], {"/eot/state": "EotState"}, []))
    nodes.append(NodePlan("dynamics", "nodes.dynamics_node", [], {"/train/state": "TrainState"},
                          [exchange_topic(j) for j in range(1, n + 1)] + ["/loco/state"]))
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
