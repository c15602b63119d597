"""`heavyhaul sensitivity` on the small train: Morris screening where one parameter provably does nothing to an
output (the locomotives' running resistance cannot reach the brake cylinders: its mu* is 0) and one provably does
(the service port); Sobol indices of an output additive in two parameters (the running resistance's energy over a
fifth of a second, linear in the loaded wagons' and the locomotives' constant terms) sum to about 1; the rows equal the
per-case reports; a resumed analysis runs only the missing cases; every refusal before anything runs. The
analysis layer itself against closed forms: a linear function's elementary effects are its slopes times the range."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

from conftest import HEAVYHAUL, ROOT, SCENARIOS, run_cli
import ros_heavyhaul as hh
from ros_heavyhaul.analysis import sensitivity as sens
from ros_heavyhaul.analysis import speeds
from ros_heavyhaul.analysis.report import report_bag
from ros_heavyhaul.scenario.params import all_fields, plausible_ranges

SMALL = SCENARIOS / "test_small.yaml"
SHORT = ["--set", "duration_s=1.5"]
NOTHING, SOMETHING = "params.resistance.loco_a", "params.valve.service_d_m"


def rows(path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def morris_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("sens") / "morris"
    res = run_cli("sensitivity", SMALL, *SHORT, "--params", NOTHING, SOMETHING, "--outputs", "mean_bc_final_kpa",
                  "latest_brake_start_s", "energy.resistance_mj", "--n", "3", "--jobs", "2", "--out", out,
                  timeout=600)
    assert res.returncode == 0, res.stderr
    return out, res


def test_morris_finds_the_parameter_that_acts_and_the_one_that_cannot(morris_out):
    out, res = morris_out
    table = {(r["parameter"], r["output"]): r for r in rows(out / "sensitivity.csv")}
    assert float(table[(NOTHING, "mean_bc_final_kpa")]["mu_star"]) == 0.0           # exactly: no path to the brake
    assert float(table[(SOMETHING, "mean_bc_final_kpa")]["mu_star"]) > 0.1           # kPa, over its range
    # and the other way round for the resistance's energy: the service port moves it only through the brake
    assert float(table[(NOTHING, "energy.resistance_mj")]["mu_star"]) > 0.0
    assert "mean_bc_final_kpa" in res.stdout and "mu*" in res.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cases"] == 9 and summary["failed"] == 0
    assert summary["outputs"]["mean_bc_final_kpa"]["ranking"][0] == SOMETHING
    for p in ("mean_bc_final_kpa_tornado.png", "mean_bc_final_kpa_mu_sigma.png"):
        assert (out / "plots" / p).stat().st_size > 5000


def test_cases_parquet_rows_are_the_case_reports(morris_out):
    out, _ = morris_out
    df = pd.read_parquet(out / "cases.parquet")
    assert len(df) == 9 and (df["status"] == "completed").all()
    for _, r in df.iterrows():
        rep = report_bag(out / "cases" / r["case"])
        assert r["mean_bc_final_kpa"] == rep.brake["mean_bc_final_kpa"]
        start = rep.brake["latest_brake_start"]["t_s"]        # None: a wagon that never braked, NaN in the row
        assert r["latest_brake_start_s"] == start or (start is None and np.isnan(r["latest_brake_start_s"]))
        assert r["energy.resistance_mj"] == rep.energy["resistance_mj"]
        # the inputs are what the case ran with (its bag's parameters in force)
        meta = hh.open_bag(out / "cases" / r["case"]).meta
        assert meta.params["valve"]["service_d_m"] == r[SOMETHING]
        assert meta.params["resistance"]["loco_a"] == r[NOTHING]


def test_resume_after_a_kill_runs_only_the_missing_cases(morris_out, tmp_path):
    out, _ = morris_out
    before = (out / "sensitivity.csv").read_text()
    args = ["sensitivity", str(SMALL), *SHORT, "--params", NOTHING, SOMETHING, "--outputs", "mean_bc_final_kpa",
            "latest_brake_start_s", "energy.resistance_mj", "--n", "3", "--jobs", "1"]
    killed = tmp_path / "killed"
    proc = subprocess.Popen([*HEAVYHAUL, *args, "--out", str(killed)], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while len(list((killed / "cases").glob("*.row.json")) if (killed / "cases").exists() else []) < 2:
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)          # the analysis and the worker running its case
        proc.wait()
    done = len(list((killed / "cases").glob("*.row.json")))
    assert 2 <= done < 9
    res = run_cli(*args, "--out", killed, timeout=600)
    assert res.returncode == 0, res.stderr
    assert f"9 cases, {done} finished earlier, {9 - done} to run" in res.stderr
    assert (killed / "sensitivity.csv").read_text() == before        # the same analysis as the uninterrupted one
    other = run_cli(*args[:-4], "--n", "4", "--out", killed, timeout=120)
    assert other.returncode == 2 and "another design" in other.stderr


def test_sobol_indices_of_an_additive_output_sum_to_one(tmp_path):
    out = tmp_path / "sobol"
    res = run_cli("sensitivity", SMALL, "--set", "duration_s=0.2", "--params", "params.resistance.loco_a",
                  "params.resistance.wagon_a", "--outputs", "energy.resistance_mj", "--method", "sobol", "--n", "32",
                  "--jobs", "2", "--out", out, timeout=900)
    assert res.returncode == 0, res.stderr
    t = {r["parameter"]: r for r in rows(out / "sensitivity.csv")}
    s1 = sum(float(r["S1"]) for r in t.values())
    st = sum(float(r["ST"]) for r in t.values())
    assert s1 == pytest.approx(1.0, abs=0.1) and st == pytest.approx(1.0, abs=0.1)
    assert len(pd.read_parquet(out / "cases.parquet")) == 32 * 4
    # the loaded wagons' constant term acts on 24 wagons of 100 t, the locomotives' on two of 200 t: it matters more
    assert float(t["params.resistance.wagon_a"]["ST"]) > float(t["params.resistance.loco_a"]["ST"])


def test_the_analysis_layer_on_closed_forms():
    """Morris on unit ranges: y = 3 a + 0 b + c^2 has every elementary effect of a equal to its slope (mu* 3,
    sigma 0), none of b (mu* 0), and c's vary (sigma > 0). Sobol: an additive y = 2 a + b on uniform inputs has
    S1 = ST = 4/5 and 1/5."""
    ranges = {"a": (0.0, 1.0, "t"), "b": (0.0, 1.0, "t"), "c": (0.0, 1.0, "t")}
    d = sens.make_design("morris", ["a", "b", "c"], 20, 3, ranges=ranges)
    X = d.samples()
    res, info = sens.analyse(d, X, 3 * X[:, 0] + 0 * X[:, 1] + X[:, 2] ** 2)
    assert res["b"]["mu_star"] == 0.0 and res["a"]["mu_star"] == pytest.approx(3.0, rel=1e-9)
    assert res["a"]["sigma"] == pytest.approx(0.0, abs=1e-9) and res["c"]["sigma"] > 0     # linear vs curved
    assert info["ranking"] == ["a", "c", "b"]
    s = sens.make_design("sobol", ["a", "b"], 1024, 3, ranges=ranges)
    X = s.samples()
    res, _ = sens.analyse(s, X, 2 * X[:, 0] + 1 * X[:, 1])
    assert res["a"]["S1"] == pytest.approx(0.8, abs=0.05) and res["b"]["S1"] == pytest.approx(0.2, abs=0.05)
    assert res["a"]["ST"] == pytest.approx(0.8, abs=0.05)
    # a failed case costs Morris its trajectory, and says so
    d2 = sens.make_design("morris", ["a", "b"], 4, 3, ranges=ranges)
    X2 = d2.samples()
    y = 3 * X2[:, 0]
    y[1] = np.nan
    _, info = sens.analyse(d2, X2, y)
    assert info["cases_lost"] == 1 and info["trajectories_used"] == 3


def test_every_range_holds_its_default_and_names_a_basis():
    defaults = {f.key: f.default for f in all_fields()}
    ranges = plausible_ranges()
    for k, (lo, hi, why) in ranges.items():
        assert lo < hi and lo <= defaults[k] <= hi, k
        assert why.split(":")[0] in ("spread", "judgement", "tolerance", "calibration"), k
    res = run_cli("check", "--params", "--ranges", timeout=60)
    assert res.returncode == 0 and f"{len(ranges)} parameters with a plausible range" in res.stdout


def test_report_scalars_are_the_reports_own(morris_out):
    out, _ = morris_out
    rep = json.loads(next(p for p in (out / "cases").glob("*.json") if not p.name.endswith(".row.json")).read_text())

    def flat(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from flat(v, f"{prefix}{k}.")
            elif isinstance(v, (int, float)) and not isinstance(v, bool) or v is None:
                yield f"{prefix}{k}"
    keys = {k for k in flat(rep) if not k.startswith("provenance")}
    assert keys | {"couplers.exceedances"} >= sens.REPORT_SCALARS
    reached = {k for k in keys if speeds.is_path(k)}        # the speeds the lead reached: a family of paths
    assert all(sens.output_path(k) == k for k in reached)
    assert not (keys - sens.REPORT_SCALARS - reached - {"run.nodes", "run.submodels"})


def test_scenario_values_vary_beside_the_parameters(tmp_path):
    """The S-N exponent is a scenario value with a range (3 .. 6) that no physics sees: as an output it is its own
    input (mu* = the whole range, 3), and it cannot move the lead's speed (mu* 0); the initial speed moves the
    speed after 0.5 s by its whole range (40 km/h) less what its effect on the brakes' friction takes."""
    out = tmp_path / "sv"
    res = run_cli("sensitivity", SMALL, "--set", "duration_s=0.5", "--params", "analysis.sn_exponent",
                  "train.initial_speed_kmh", "--outputs", "couplers.fatigue.sn_exponent", "lead.final_speed_kmh",
                  "--n", "2", "--jobs", "2", "--out", out, timeout=600)
    assert res.returncode == 0, res.stderr
    t = {(r["parameter"], r["output"]): float(r["mu_star"]) for r in rows(out / "sensitivity.csv")}
    assert t[("analysis.sn_exponent", "couplers.fatigue.sn_exponent")] == pytest.approx(3.0, rel=1e-12)
    assert t[("train.initial_speed_kmh", "couplers.fatigue.sn_exponent")] == 0.0
    assert t[("analysis.sn_exponent", "lead.final_speed_kmh")] == 0.0
    assert t[("train.initial_speed_kmh", "lead.final_speed_kmh")] == pytest.approx(40.0, rel=0.02)
    design = json.loads((out / "design.json").read_text())
    assert design["bounds"] == [[3.0, 6.0], [40.0, 80.0]]
    refused = run_cli("sensitivity", SMALL, "--params", "brake.eot_delay_s", SOMETHING, "--out", tmp_path / "x",
                      timeout=60)
    assert refused.returncode == 2 and "brake.eot_delay_s: has no range" in refused.stderr


def test_refusals_before_anything_runs(tmp_path):
    out = tmp_path / "x"
    cases = [(["--params", "params.no.such"], "no such parameter"),
             (["--params", "params.valve.bc_diameter_m", NOTHING], "has no range"),
             (["--params", "params.zzz.*"], "matches no parameter"),
             (["--outputs", "largest_compresion_kn"], "did you mean largest_compression_kn"),
             (["--params", NOTHING, SOMETHING, "--set", "params.resistance.loco_a=5"], "outside its range"),
             (["--params", NOTHING], "at least two"),
             (["--method", "sobol", "--n", "10", "--params", NOTHING, SOMETHING], "power of two")]
    for extra, why in cases:
        res = run_cli("sensitivity", SMALL, "--out", out, *extra, timeout=60)
        assert res.returncode == 2 and why in res.stderr, (extra, res.stderr)
        assert not out.exists()
