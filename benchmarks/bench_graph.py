"""Cost of the node graph per lockstep round, and where it goes (printed numbers, not a timed test).

    python benchmarks/bench_graph.py                                  # validation_50kpa, 20 s, full graph
    python benchmarks/bench_graph.py --set duration_s=100             # the whole 100 s case
    python benchmarks/bench_graph.py --scenario scenarios/test_small.yaml
    python benchmarks/bench_graph.py --exchange 20 40 100 200 [--readme]   # the exchange step traded (block
                                                                           # graphexchange)

Per node and round (from the StepDone acknowledgements the coordinator sums): CPU time of the node's
executor thread inside the physics core, converting messages to core types and back, and publishing; wall
time waiting (tick received to the window's end, less that CPU); and the CPU time of the whole process,
whose rest after physics, conversion and publishing is the executor (waits, taking and deserializing
messages, callbacks) and the DDS library's own threads.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ros_heavyhaul.graph.launcher import Graph  # noqa: E402
from ros_heavyhaul.sim.assemble import build_model  # noqa: E402
from ros_heavyhaul.scenario.schema import load_scenario  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--scenario", default=str(ROOT / "scenarios" / "validation_50kpa.yaml"))
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--readme", action="store_true", help="write the result into README.md between its markers "
                   "(the default scenario and duration only)")
    p.add_argument("--exchange", nargs="+", type=float, metavar="MS",
                   help="the whole validation case through the graph at these exchange steps (window 0.5 s): wall "
                   "time per simulated second, the halo, and what the step moves (against the smallest, in one "
                   "process)")
    a = p.parse_args()
    if a.exchange:
        return exchange_table(a.exchange, a.readme)
    if a.readme and (a.set or a.scenario != p.get_default("scenario")):
        p.error("--readme writes the default case only (no --scenario or --set)")
    if a.readme:
        a.set = ["duration_s=100"]
    sets = a.set if any(s.startswith("duration_s=") for s in a.set) else a.set + ["duration_s=20"]
    model = build_model(load_scenario(a.scenario, sets))
    with tempfile.TemporaryDirectory() as d:
        res = Graph(model, Path(d) / "bag", quiet=True).run()
    s = res.stats
    if not res.status.completed:
        print(f"run {res.status.text}")
        return 1
    from readme_blocks import block_output
    with block_output("graphcost", "benchmarks/bench_graph.py --readme", a.readme, fence=True):
        table(model, s)
    return 0


def exchange_table(steps: list[float], readme: bool) -> int:
    import shutil
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from readme_blocks import block_output
    from step_accuracy import brake_run, compare
    from ros_heavyhaul.physics.brake_submodel import halo_cells
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="graph_exchange_"))
    ref = None
    for ms in sorted(steps):
        sets = ["duration_s=100", f"schedule.exchange_step_ms={ms:g}",
                f"schedule.window_rounds={max(1, int(round(500 / ms)))}"]
        model = build_model(load_scenario(ROOT / "scenarios" / "validation_50kpa.yaml", sets))
        res = Graph(model, tmp / f"g{ms:g}", quiet=True).run()
        if not res.status.completed:
            print(f"{ms:g} ms: run {res.status.text}")
            return 1
        one = brake_run("validation_50kpa", 4.0, 2.0, tmp, sets[1:])
        ref = ref or one
        c = compare(ref, one)
        rows.append((ms, halo_cells(2, model.timing.brake_substeps), res.stats["ms_per_round"] / ms, c))
        print(f"  {ms:g} ms: {rows[-1][2]:.3f} s wall per simulated second", file=sys.stderr, flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    with block_output("graphexchange", "benchmarks/bench_graph.py --exchange " + " ".join(f"{m:g}" for m in steps)
                      + " --readme", readme):
        print(f"The whole validation case (100 s) through the default graph on this machine "
              f"({__import__('os').cpu_count()} cores), windows of 0.5 s; the step's effect on the unsplit model in "
              f"one process against {rows[0][0]:g} ms:")
        print()
        print("| exchange step | halo cells each side | graph wall s per simulated s | cylinder at the end, largest "
              "difference | brake start | largest compression | largest tension |")
        print("|---:|---:|---:|---:|---:|---:|---:|")
        for ms, halo, w, c in rows:
            print(f"| {ms:g} ms | {halo} | {w:.3f} | {c['bc_final_max_abs_kpa']:.1f} kPa | "
                  f"{c['brake_start_max_abs_s'] * 1e3:.0f} ms | {c['compression_pct']:+.2f} % | "
                  f"{c['tension_pct']:+.2f} % |")
    return 0


def table(model, s: dict) -> None:
    dt_ms = model.timing.dt_ns / 1e6
    ms = s["ms_per_round"]
    print(f"{model.name}: {model.consist.n_vehicles} vehicles, {s['lockstep_nodes']} lockstep nodes + "
          f"coordinator + recorder, exchange {dt_ms:g} ms, {s['rounds_completed']} rounds: {ms:.2f} ms per round, "
          f"real-time factor {dt_ms / ms:.2f} (this machine: {__import__('os').cpu_count()} cores)")
    print("\nper round [ms]      physics  convert  publish     wait      cpu  executor (cpu - physics - convert - publish)")
    total = {"physics": 0.0, "convert": 0.0, "publish": 0.0, "cpu": 0.0}
    for n in s["compute_ms_per_round"]:
        ph, co = s["physics_ms_per_round"][n], s["compute_ms_per_round"][n]
        pu, wa, cpu = s["publish_ms_per_round"][n], s["wait_ms_per_round"][n], s["cpu_ms_per_round"][n]
        conv = co - ph
        print(f"  {n:<16} {ph:8.3f} {conv:8.3f} {pu:8.3f} {wa:8.3f} {cpu:8.3f} {cpu - ph - conv - pu:8.3f}")
        for k, v in (("physics", ph), ("convert", conv), ("publish", pu), ("cpu", cpu)):
            total[k] += v
    coord = s.get("coordinator_cpu_ms_per_round") or 0.0
    rec = s.get("recorder", {})
    print(f"  {'coordinator':<16} {'':8} {'':8} {'':8} {'':8} {coord:8.3f}")
    if rec:
        print(f"  {'recorder':<16} {'':8} {'':8} {'':8} {'':8} {rec['cpu_ms_per_round']:8.3f}   "
              f"({rec['messages_per_round']:.1f} messages per round)")
    cpu_all = total["cpu"] + coord + rec.get("cpu_ms_per_round", 0.0)
    print(f"\n  all processes: {cpu_all:.2f} ms CPU per round on {__import__('os').cpu_count()} cores; physics "
          f"{total['physics']:.2f}, conversion {total['convert']:.2f}, publishing {total['publish']:.2f}, "
          f"executor and transport {cpu_all - total['physics'] - total['convert'] - total['publish']:.2f}")


if __name__ == "__main__":
    raise SystemExit(main())
