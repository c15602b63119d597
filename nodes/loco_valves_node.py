"""Locomotive brake valve node: DK-2 handle, equalizing reservoirs, remote radio lag, traction demands."""

from __future__ import annotations

from nodes.common import TYPES, LockstepNode, load_model, node_args, run_node
from ros_heavyhaul import codec
from ros_heavyhaul.schedule import LocoStepper


class LocoValvesNode(LockstepNode):
    def __init__(self, model):
        super().__init__("loco_valves", model)
        self.stepper = LocoStepper(model)
        self.dt_ns = model.timing.dt_ns

    def initial(self):
        return [("/loco/state", codec.loco_msg(TYPES, self.stepper.initial(), 0, 0))]

    def compute(self, k, t_ns, cmd, inputs):
        out = self.physics(self.stepper.round, k, t_ns, cmd)
        return [("/loco/state", codec.loco_msg(TYPES, out, k + 1, t_ns + self.dt_ns))]


def main(argv=None) -> int:
    args = node_args(argv)
    return run_node(lambda: LocoValvesNode(load_model(args.scenario_json)))


if __name__ == "__main__":
    raise SystemExit(main())
