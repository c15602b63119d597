"""Compile (and cache) the numba kernels once, so that node processes start without compiling."""

from __future__ import annotations

import time
from pathlib import Path

from .model import build_model
from .scenario import load_scenario
from .schedule import InprocGraph
from .commands import Command, Handle


def main() -> int:
    t0 = time.perf_counter()
    sc = load_scenario(Path(__file__).resolve().parents[1] / "scenarios" / "test_small.yaml",
                       ["duration_s=0.05", "brake.submodels=2"])
    graph = InprocGraph(build_model(sc))
    for k in range(3):
        graph.round(k, Command(Handle.SERVICE, 50e3))
    print(f"numba kernels compiled and cached in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
