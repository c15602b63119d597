"""The partitioned brake model against the unsplit one (short versions; the full validation and 100 kPa
cases over exchange steps of 1-20 ms are in benchmarks/equivalence.py). Same schedule as the graph, which
tests/test_graph.py shows gives identical numbers."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENARIOS
from ros_heavyhaul.commands import Command
from ros_heavyhaul.model import build_model
from ros_heavyhaul.scenario import load_scenario
from ros_heavyhaul.schedule import InprocGraph

# two 27-wagon blocks (the study's sub-model size) behind their locomotives, split in 4 or not at all
TRAIN = ["train.formation=[{vehicle: HXD1}, {vehicle: C80, count: 27}, {vehicle: HXD1}, {vehicle: C80, count: 27}]",
         "brake.remote_lag_s=1.0", "brake.eot_delay_s=2.0", "duration_s=12",
         "commands.script=[{t_s: 0.5, handle: service, reduction_kpa: 100.0}, {t_s: 8.0, handle: release}]"]


def run(submodels: int, exchange_ms: float):
    model = build_model(load_scenario(SCENARIOS / "test_small.yaml",
                                      TRAIN + [f"brake.submodels={submodels}", f"schedule.exchange_step_ms={exchange_ms}"]))
    g = InprocGraph(model)
    bc = []
    for k in range(model.timing.n_rounds):
        st = g.round(k, model.script.at(k * model.timing.dt_ns, Command()))
        bc.append(np.concatenate([st.brakes[j].brake_cylinder_pa for j in sorted(st.brakes)]))
    b = [st.brakes[j] for j in sorted(st.brakes)]
    cat = lambda attr: np.concatenate([getattr(x, attr) for x in b])  # noqa: E731
    return {"bc": np.array(bc), "bc_max": cat("brake_cylinder_max_pa"), "start": cat("brake_start_ns") * 1e-9,
            "release": cat("release_start_ns") * 1e-9, "tension": st.train.max_tension_n.max(),
            "compression": st.train.max_compression_n.max()}


@pytest.mark.parametrize("exchange_ms", [2.0, 10.0])
def test_partitioned_equals_unsplit_within_the_issue_limits(exchange_ms):
    split, whole = run(4, exchange_ms), run(1, exchange_ms)
    assert np.all(split["start"] > 0) and np.all(whole["start"] > 0)            # every wagon applied
    assert np.max(np.abs(split["bc_max"] - whole["bc_max"])) <= 2e3               # cylinder maxima, 2 kPa
    assert np.max(np.abs(split["start"] - whole["start"])) <= 0.05                # brake start, 0.05 s
    assert np.max(np.abs(split["release"] - whole["release"])) <= 0.05            # release start, 0.05 s
    assert split["tension"] == pytest.approx(whole["tension"], rel=0.02)          # coupler extremes, 2 %
    assert split["compression"] == pytest.approx(whole["compression"], rel=0.02)
    # at equal times the cylinders agree but for the steep fills, where a time shift of a few ms shows
    d = np.abs(split["bc"] - whole["bc"])
    assert np.mean(d > 2e3) < 0.02
