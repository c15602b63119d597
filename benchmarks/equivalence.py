"""The partitioned brake model against the unsplit one, over the communication step.

    python benchmarks/equivalence.py                       # validation_50kpa and reduction_100kpa, 4-100 ms
    python benchmarks/equivalence.py --steps 10 --cases validation_50kpa

For every case and exchange step it runs the scenario twice in one process (the schedule is the graph's,
so a graph run gives the same numbers; tests/test_graph.py checks that): with the scenario's sub-models
and with ``brake.submodels=1`` (the unsplit reference at the same exchange step). It prints the largest
brake-cylinder pressure difference over every wagon and recorded time (10 Hz) and in the per-wagon maxima,
the largest difference in brake start time, and the relative difference of the largest tensile and
compressive coupler forces, against the equivalence limits (2 kPa, 0.05 s, 2 %). A second table compares the
unsplit model at each exchange step with the unsplit model at the smallest one: what the exchange step
itself changes (the locomotive and EOT valve settings, the traction and electric-brake demands and the
command times move in exchange steps; the brake pipe and valves and the dynamics integrate at the scenario's
steps, 4 ms).
Runs are cached in --out (delete it after changing the code).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ros_heavyhaul.bag.read import read_run  # noqa: E402
from ros_heavyhaul.analysis.report import build_report  # noqa: E402


def run(case: str, out: Path, sets: list[str], reuse: bool = False) -> Path:
    if reuse and (out / "metadata.yaml").exists():
        return out
    shutil.rmtree(out, ignore_errors=True)        # an interrupted earlier run: start it again
    # --keep-split: the scenario's sub-models as set (the default --inproc would run one per core)
    cmd = [sys.executable, "-m", "ros_heavyhaul.cli", "run", str(ROOT / "scenarios" / f"{case}.yaml"), "--inproc",
           "--keep-split", "--bag", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True)
    return out


def compare(split: Path, whole: Path) -> dict:
    a, b = read_run(split), read_run(whole)
    ra, rb = build_report(a), build_report(b)
    _, ia, ib = np.intersect1d(a.brake_t_ns, b.brake_t_ns, return_indices=True)   # samples at common times
    bc = float(np.max(np.abs(a.bc_pa[ia] - b.bc_pa[ib]))) / 1e3
    bc_max = max(abs(x - y) for x, y in zip(ra.brake["wagon_bc_max_kpa"], rb.brake["wagon_bc_max_kpa"]))
    starts = [(x, y) for x, y in zip(ra.brake["wagon_brake_start_s"], rb.brake["wagon_brake_start_s"])]
    dt_start = max((abs(x - y) for x, y in starts if x is not None and y is not None), default=0.0)
    missing = sum((x is None) != (y is None) for x, y in starts)

    def rel(key):
        x, y = ra.couplers[key]["kn"], rb.couplers[key]["kn"]
        return 100.0 * abs(x - y) / y

    return {"bc_kpa": bc, "bc_max_kpa": bc_max, "start_s": dt_start, "start_missing": missing,
            "tension_pct": rel("largest_tension"), "compression_pct": rel("largest_compression")}


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--cases", default="validation_50kpa,reduction_100kpa")
    p.add_argument("--steps", default="4,8,20,40,80,100", help="exchange steps [ms], multiples of 4")
    p.add_argument("--out", default=str(ROOT / "bags" / "equivalence"))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--readme", action="store_true", help="write both tables into README.md between their markers")
    p.add_argument("--reuse", action="store_true", help="re-read the bags already in --out instead of running them "
                   "(they may come from other code: not with --readme)")
    a = p.parse_args()
    if a.readme and a.reuse:
        p.error("--readme writes what this code computes: not with --reuse")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = [float(s) for s in a.steps.split(",")]
    jobs = []
    for case in a.cases.split(","):
        for ms in steps:
            common = [f"schedule.exchange_step_ms={ms:g}"]      # the scenario's integration steps (4 ms)
            jobs.append((case, ms, out / f"{case}_{ms:g}ms_split", common))
            jobs.append((case, ms, out / f"{case}_{ms:g}ms_whole", common + ["brake.submodels=1"]))
    with ThreadPoolExecutor(a.jobs) as pool:
        list(pool.map(lambda j: run(j[0], j[2], j[3], a.reuse), jobs))
    from readme_blocks import block_output
    script = "benchmarks/equivalence.py --readme"
    with block_output("equivalence", script, a.readme):
        split_table(a, out, steps)
    ref = steps[0]
    print(f"\nThe unsplit model at each exchange step against the unsplit model at {ref:g} ms:\n")
    with block_output("stepeffect", script, a.readme):
        step_table(a, out, steps)
    return 0


def split_table(a, out: Path, steps: list[float]) -> None:
    print("| case | exchange step | max BC difference (10 Hz samples / per-wagon maxima) | max brake start "
          "difference | largest tension difference | largest compression difference | within 2 kPa, 0.05 s, 2 % |")
    print("|---|---:|---|---:|---:|---:|---|")
    for case in a.cases.split(","):
        for ms in steps:
            c = compare(out / f"{case}_{ms:g}ms_split", out / f"{case}_{ms:g}ms_whole")
            ok = (max(c["bc_kpa"], c["bc_max_kpa"]) <= 2.0 and c["start_s"] <= 0.05 and c["start_missing"] == 0
                  and c["tension_pct"] <= 2.0 and c["compression_pct"] <= 2.0)
            missing = f" ({c['start_missing']} wagons braked in one run only)" if c["start_missing"] else ""
            print(f"| {case} | {ms:g} ms | {c['bc_kpa']:.3f} / {c['bc_max_kpa']:.3f} kPa | {c['start_s']:.3f} s{missing} | "
                  f"{c['tension_pct']:.2f} % | {c['compression_pct']:.2f} % | {'yes' if ok else 'no'} |")


def step_table(a, out: Path, steps: list[float]) -> None:
    ref = steps[0]
    print("| case | exchange step | max BC difference (10 Hz samples / per-wagon maxima) | max brake start "
          "difference | largest tension difference | largest compression difference |")
    print("|---|---:|---|---:|---:|---:|")
    for case in a.cases.split(","):
        for ms in steps[1:]:
            c = compare(out / f"{case}_{ms:g}ms_whole", out / f"{case}_{ref:g}ms_whole")
            missing = f" ({c['start_missing']} wagons braked in one run only)" if c["start_missing"] else ""
            print(f"| {case} | {ms:g} ms | {c['bc_kpa']:.3f} / {c['bc_max_kpa']:.3f} kPa | {c['start_s']:.3f} s{missing} | "
                  f"{c['tension_pct']:.2f} % | {c['compression_pct']:.2f} % |")


if __name__ == "__main__":
    raise SystemExit(main())
