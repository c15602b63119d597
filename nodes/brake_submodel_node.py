"""Brake sub-model node: one piece of the brake pipe with its wagons' valves (physics in BrakeStepper)."""

from __future__ import annotations

from nodes.common import TYPES, LockstepNode, load_model, node_args, run_node
from ros_heavyhaul import codec
from ros_heavyhaul.graph_plan import brake_topic, exchange_topic
from ros_heavyhaul.schedule import BrakeStepper


class BrakeSubmodelNode(LockstepNode):
    def __init__(self, model, index: int):
        super().__init__(f"brake_{index}", model)
        self.stepper = BrakeStepper(model, index)
        self.topic = brake_topic(index)
        self.exchange = exchange_topic(index)
        self.dt_ns = model.timing.dt_ns

    def initial(self):
        msg = codec.brake_msg(TYPES, self.stepper.initial(), 0)
        return [(self.topic, msg), (self.exchange, msg)]

    def compute(self, k, t_ns, cmd, inputs):
        bnds = {j: codec.boundaries_from(inputs[exchange_topic(j)]) for j in self.stepper.neighbours}
        loco = codec.loco_from(inputs["/loco/state"]) if "/loco/state" in inputs else None
        eot = codec.eot_from(inputs["/eot/state"]) if "/eot/state" in inputs else None
        out = self.physics(self.stepper.round, k, t_ns, cmd, bnds, loco, eot)
        msg = codec.brake_msg(TYPES, out, t_ns + self.dt_ns)
        return [(self.topic, msg), (self.exchange, msg)]


def main(argv=None) -> int:
    args = node_args(argv)
    return run_node(lambda: BrakeSubmodelNode(load_model(args.scenario_json), args.index))


if __name__ == "__main__":
    raise SystemExit(main())
