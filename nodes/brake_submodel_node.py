"""Brake sub-model node: one piece of the brake pipe with its wagons' valves (physics in BrakeStepper)."""

from __future__ import annotations

from nodes.common import TYPES, LockstepNode, load_model, node_args, run_node
from ros_heavyhaul import codec
from ros_heavyhaul.graph_plan import EOT_WINDOW, LOCO_WINDOW, brake_topic, cylinders_topic, halo_topic
from ros_heavyhaul.schedule import BrakeStepper


class BrakeSubmodelNode(LockstepNode):
    def __init__(self, model, index: int):
        super().__init__(f"brake_{index}", model)
        self.stepper = BrakeStepper(model, index)
        self.index = index
        self.topic, self.halo, self.cylinders = brake_topic(index), halo_topic(index), cylinders_topic(index)
        self.dt_ns = model.timing.dt_ns
        self.rows: list = []             # this window's cylinder pressures, state after state

    def _outputs(self, out, t_ns: int) -> list:
        res = [(self.topic, codec.brake_msg(TYPES, out, t_ns))] if self.topic_due(self.topic, t_ns) else []
        if self.halo in self.pubs and out.halo is not None:
            res.append((self.halo, codec.halo_bytes(out.halo, out.step, t_ns)))
        self.rows.append(out.brake_cylinder_pa)
        return res

    def initial(self):
        out = self.stepper.initial()
        res = self._outputs(out, 0)
        return res + self.window_outputs(-1, 1)

    def compute(self, k, t_ns, cmd, inputs):
        halos = {j: inputs[halo_topic(j)] for j in self.stepper.halo_sources}
        loco = codec.loco_from(inputs[LOCO_WINDOW]) if LOCO_WINDOW in inputs else None
        eot = codec.eot_from(inputs[EOT_WINDOW]) if EOT_WINDOW in inputs else None
        out = self.physics(self.stepper.round, k, t_ns, cmd, halos, loco, eot)
        return self._outputs(out, t_ns + self.dt_ns)

    def window_outputs(self, first, rounds):
        span = self.stepper.sub.span
        msg = codec.cylinders_msg(TYPES, first + 1, (first + 1) * self.dt_ns, self.index,
                                  span.wagons[0] if span.wagons else 0, self.rows)
        self.rows = []
        return [(self.cylinders, msg)]


def main(argv=None) -> int:
    args = node_args(argv)
    return run_node(lambda: BrakeSubmodelNode(load_model(args.scenario_json), args.index))


if __name__ == "__main__":
    raise SystemExit(main())
