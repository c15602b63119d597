"""`heavyhaul optimize` on the small train (1 s runs, the brake unsplit): an output that grows with a value ends at
the range's bound; a constructed interior optimum (the initial speed whose final speed is 50 km/h) is found within
a stated tolerance; the reported best holds its constraints; a study killed with SIGKILL and rerun ends with the
same trials as one never stopped, no finished trial run again; two local workers, a Dask LocalCluster and two
processes sharing one --out each give a valid study; a blown-up trial is recorded as failed with its reason; bad
input is refused before any trial runs, naming it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import pandas as pd
import pytest

from conftest import HEAVYHAUL, ROOT, SCENARIOS, run_cli
from ros_heavyhaul import cli
from ros_heavyhaul.analysis.report import report_bag

SMALL = SCENARIOS / "test_small.yaml"
SHORT = ["--set", "brake.submodels=1", "--set", "duration_s=1"]
SPEED = ["--vary", "train.initial_speed_kmh=30:70"]


def optimize(out, *args, trials=10, jobs=1, timeout=300):
    return run_cli("optimize", SMALL, *SHORT, *args, "--trials", trials, "--jobs", jobs, "--out", out,
                   timeout=timeout)


def trials(out) -> pd.DataFrame:
    return pd.read_parquet(out / "trials.parquet")


def sampled(out) -> list[tuple]:
    """What makes a study: each trial's number, state, values and objectives (not its wall time or bag)."""
    df = trials(out)
    cols = [c for c in df.columns if c not in ("wall_s", "bag", "case")]
    return [tuple(r) for r in df[cols].itertuples(index=False)]


@pytest.fixture(scope="module")
def monotone(tmp_path_factory):
    """The distance run in 1 s grows with the initial speed: minimized, the best ends at the range's low end."""
    out = tmp_path_factory.mktemp("opt") / "monotone"
    res = optimize(out, *SPEED, "--minimize", "lead.distance_m", trials=12, jobs=2)
    assert res.returncode == 0, res.stderr
    return out, res


def test_a_monotone_output_ends_at_the_bound_and_best_yaml_reruns_it(monotone, tmp_path):
    out, res = monotone
    df = trials(out)
    assert len(df) == 12 and (df["state"] == "complete").all()
    # trial 0 is the scenario's own handling (60 km/h), the gain told against it
    assert df.loc[0, "baseline"] and df.loc[0, "train.initial_speed_kmh"] == 60.0
    assert "the scenario's own handling (trial 0)" in res.stdout and "% against the scenario's own" in res.stdout
    # the distance is the speed times the second (less what the brakes took): monotone, so the best is at the bound
    best = df.loc[df["lead.distance_m"].idxmin()]
    assert best["train.initial_speed_kmh"] < 30.0 + 0.05 * 40.0            # within 5 % of the range of the bound
    assert best["lead.distance_m"] == pytest.approx(best["train.initial_speed_kmh"] / 3.6 * 1.0, rel=0.02)
    # best.yaml is the base scenario with the chosen value: a plain run of it gives the trial's numbers
    text = (out / "best.yaml").read_text()
    assert f"trial {int(best['trial'])}" in text
    run = run_cli("run", out / "best.yaml", "--inproc", "--bag", tmp_path / "rerun", "--quiet", timeout=300)
    assert run.returncode == 0, run.stderr
    rep = report_bag(tmp_path / "rerun")
    assert rep.lead["distance_m"] == pytest.approx(best["lead.distance_m"], rel=1e-9)
    assert rep.couplers["largest_compression"]["kn"] == pytest.approx(best["couplers.largest_compression.kn"],
                                                                      rel=1e-9)


def test_the_study_page_renders(monotone, tmp_path):
    from test_html_report import CHROMIUM, check_page
    out, _ = monotone
    page = out / "study.html"
    text = page.read_text()
    assert "best_report.html" in text and (out / "best_report.html").exists()
    payload = json.loads(text.split("id='hh-data'>", 1)[1].split("</script>", 1)[0])
    assert len(payload["trials"]) == 12 and payload["importance"][0]["train.initial_speed_kmh"] == pytest.approx(1.0)
    if CHROMIUM is None:
        pytest.skip("chromium is not installed here (make setup installs it as root)")
    check_page(tmp_path, page, plots=3)


def test_an_interior_optimum_is_found_within_its_tolerance(tmp_path):
    """|final speed - 50 km/h| over the initial speed: zero at the speed whose second of braking ends at 50 km/h,
    inside 30..70; the best trial comes within 0.5 km/h of it (1.25 % of the range) in 24 trials."""
    out = tmp_path / "interior"
    res = optimize(out, *SPEED, "--minimize", "abs(lead.final_speed_kmh - 50)", trials=24, jobs=2)
    assert res.returncode == 0, res.stderr
    df = trials(out)
    best = df.loc[df["abs(lead.final_speed_kmh - 50)"].idxmin()]
    assert abs(best["lead.final_speed_kmh"] - 50.0) <= 0.5
    assert 50.0 < best["train.initial_speed_kmh"] < 52.0           # the brakes took a little of the speed
    # the trials cluster about it once TPE models (its random start is a quarter of the study)
    late = df[df["trial"] >= 12]
    assert (late["abs(lead.final_speed_kmh - 50)"] < 5.0).sum() >= len(late) // 2


def test_constraints_are_honoured_by_the_reported_best(tmp_path):
    """Minimize the final speed over the initial speed and the release time (0.3..0.9 s), the final speed at least
    45 km/h and the largest compression at most 200 kN: the best trial holds every constraint, some trials did not
    (the bound is active), and no feasible trial is better."""
    out = tmp_path / "constrained"
    res = optimize(out, *SPEED, "--vary", "commands.script[1].t_s=0.3:0.9", "--set", "commands.script[1].t_s=0.5",
                   "--minimize", "lead.final_speed_kmh", "--constraint", "lead.final_speed_kmh>=45",
                   "--constraint", "couplers.largest_compression.kn<=200", trials=14, jobs=2)
    assert res.returncode == 0, res.stderr
    df = trials(out)
    summary = json.loads((out / "summary.json").read_text())
    best = summary["best"]
    assert best["lead.final_speed_kmh"] >= 45.0 and best["couplers.largest_compression.kn"] <= 200.0
    assert best["feasible"] and best["constraint: lead.final_speed_kmh>=45"] <= 0.0
    assert (~df["feasible"]).any() and (df["lead.final_speed_kmh"] < 45.0).any()
    feasible = df[df["feasible"]]
    assert best["lead.final_speed_kmh"] == feasible["lead.final_speed_kmh"].min() < 47.0
    from ros_heavyhaul.scenario.schema import load_scenario
    sc = load_scenario(out / "best.yaml")
    assert sc.commands.script[1].t_s == best["commands.script[1].t_s"]
    assert sc.train.initial_speed_kmh == best["train.initial_speed_kmh"]


def test_a_killed_study_resumes_to_the_trials_of_one_never_stopped(tmp_path):
    args = [*SPEED, "--vary", "commands.script[0].reduction_kpa=30:90", "--minimize", "largest_compression_kn"]
    whole = optimize(tmp_path / "whole", *args, trials=8)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "killed"
    proc = subprocess.Popen([*HEAVYHAUL, "optimize", str(SMALL), *SHORT, *args, "--trials", "8", "--jobs", "1",
                             "--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while len(list((out / "cases").glob("*.row.json")) if (out / "cases").exists() else []) < 3:
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)            # the study and the case it was running
        proc.wait()
    first = sorted((out / "cases").glob("*.row.json"))
    assert 3 <= len(first) < 8
    before = {p.name: p.read_text() for p in first}
    resumed = optimize(out, *args, trials=8)
    assert resumed.returncode == 0, resumed.stderr
    ran = [ln for ln in resumed.stderr.splitlines() if ln.startswith("trial ")]
    assert len(ran) == 8 - len(first) or len(ran) == 8 - len(first) + 1       # a row written just before the kill
    assert {p.name: p.read_text() for p in first} == before          # no finished trial was run again
    assert sampled(out) == sampled(tmp_path / "whole")
    assert (trials(out)["state"] == "complete").all()


def test_a_trial_killed_while_it_was_asked_gets_the_values_of_one_never_stopped(tmp_path):
    """A kill between the journal's lines of one ask leaves a running trial with some of its values: the rerun takes
    it over, replays the ask for the missing ones and ends with the trials of a study never stopped."""
    import optuna

    from ros_heavyhaul.analysis import optimize as opt
    args = [*SPEED, "--vary", "commands.script[0].reduction_kpa=30:90", "--minimize", "largest_compression_kn"]
    whole = optimize(tmp_path / "whole", *args, trials=4)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "partial"
    assert optimize(out, *args, trials=3).returncode == 0
    asked = optuna.load_study(study_name=opt.STUDY, storage=opt.storage(tmp_path / "whole")).trials[3]
    study = optuna.load_study(study_name=opt.STUDY, storage=opt.storage(out))
    first = next(iter(asked.distributions))
    tid = study._storage.create_new_trial(study._study_id)          # what a kill after the first value leaves
    dist = asked.distributions[first]
    study._storage.set_trial_param(tid, first, dist.to_internal_repr(asked.params[first]), dist)
    resumed = optimize(out, *args, trials=4)
    assert resumed.returncode == 0, resumed.stderr
    assert sampled(out) == sampled(tmp_path / "whole")
    assert (trials(out)["state"] == "complete").all()


def test_two_local_workers_a_dask_cluster_and_two_processes_give_valid_studies(tmp_path):
    from distributed import LocalCluster

    args = [*SPEED, "--minimize", "lead.distance_m"]
    local = optimize(tmp_path / "local", *args, trials=6, jobs=2)
    assert local.returncode == 0, local.stderr
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask = run_cli("optimize", SMALL, *SHORT, *args, "--trials", 6, "--scheduler", cluster.scheduler_address,
                       "--out", tmp_path / "dask", timeout=600)
    assert dask.returncode == 0, dask.stderr
    assert "2 at a time on the Dask cluster" in dask.stderr
    # the same seed and batch (two at a time): the same trials, whichever ran them
    assert sampled(tmp_path / "dask") == sampled(tmp_path / "local")
    # two processes on one --out share the study: every trial once, none run twice
    shared = tmp_path / "shared"
    cmd = [*HEAVYHAUL, "optimize", str(SMALL), *SHORT, *args, "--trials", "8", "--jobs", "1", "--out", str(shared)]
    first = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not (shared / "study.json").exists():
        assert first.poll() is None
        time.sleep(0.05)
    second = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    out1, err1 = first.communicate(timeout=300)
    assert first.returncode == 0 and second.returncode == 0, err1 + second.stderr
    df = trials(shared)
    ran = [ln for ln in err1.splitlines() + second.stderr.splitlines() if ln.startswith("trial ")]
    assert len(df) >= 8 and (df["state"] == "complete").all() and len(ran) == len(df)
    assert sorted(df["trial"]) == list(range(len(df))) and df["case"].is_unique
    assert len(list((shared / "cases").glob("*.row.json"))) == len(df)
    assert [ln for ln in second.stderr.splitlines() if ln.startswith("trial ")], "the second process ran no trial"


def test_a_trial_between_its_ask_and_its_workers_name_is_not_taken_for_a_dead_workers(tmp_path):
    """The race the shared study once lost (a trial run by both processes): a worker asks a trial and, before it
    writes its name into it, another looks for trials left by dead workers. The claim lock makes the other wait
    until the name is there, so it takes nothing over; a trial whose worker really is gone is still taken."""
    import threading

    import optuna

    from ros_heavyhaul.analysis.optimize import Worker, _take_over, storage
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    study = optuna.create_study(storage=storage(tmp_path), study_name="s")
    dists = {"x": optuna.distributions.FloatDistribution(0, 1)}
    a, b = Worker(tmp_path), Worker(tmp_path, "-other")     # two workers of one process: their names differ
    taken: list[int] = []

    def look() -> None:
        with b.claiming():
            taken.extend(_take_over(study, b))
    other = threading.Thread(target=look)
    with a.claiming():
        t = study.ask(dists)
        other.start()
        other.join(timeout=0.5)
        assert other.is_alive(), "the other worker looked while the trial had no worker's name"
        t.set_user_attr("worker", a.id)
    other.join(timeout=30)
    assert not other.is_alive() and taken == []
    # a trial named for a worker whose lock is free (gone) is taken over
    gone = study.ask(dists)
    gone.set_user_attr("worker", "nobody-1")
    with b.claiming():
        assert _take_over(study, b) == [gone.number]
    a.close()
    b.close()


def test_several_objectives_give_a_pareto_set_and_a_scenario_each(tmp_path):
    out = tmp_path / "pareto"
    res = optimize(out, *SPEED, "--minimize", "lead.distance_m", "--maximize", "lead.final_speed_kmh", trials=8,
                   jobs=2)
    assert res.returncode == 0, res.stderr
    front = pd.read_csv(out / "pareto.csv")
    # both grow with the initial speed: every feasible trial is on the front
    assert len(front) == len(trials(out)) == 8
    for _, r in front.iterrows():
        text = (out / r["scenario"]).read_text()
        assert f"initial_speed_kmh: {r['train.initial_speed_kmh']!r}" in text
    assert not (out / "best.yaml").exists()


def test_a_blown_up_trial_is_recorded_with_its_reason_and_the_study_goes_on(tmp_path):
    out = tmp_path / "failing"
    res = optimize(out, "--set", "schedule.check_stability=false", "--vary", "schedule.brake_substep_ms=4,10",
                   *SPEED, "--minimize", "lead.distance_m", trials=6, jobs=2)
    df = trials(out)
    failed = df[df["state"] == "fail"]
    assert len(df) == 6 and len(failed) >= 1 and (df["state"] == "complete").any()
    assert (failed["schedule.brake_substep_ms"] == "10").all()
    assert failed["error"].str.contains("StateError").all() and failed["error"].str.contains("blew up").all()
    assert res.returncode == 0 and "failed (their reasons: trials.parquet" in res.stdout


def test_the_time_to_a_speed_is_an_objective_and_a_speed_never_reached_fails_the_trial(tmp_path):
    """An emergency from 60.5..63 km/h for 3 s: the time to 60 km/h grows with the initial speed (best at the low
    bound); a train that started too fast to fall to 60 km/h within the run has no such time, so its trial is
    recorded as failed naming the output, and the study goes on."""
    out = tmp_path / "speed"
    res = run_cli("optimize", SMALL, "--set", "brake.submodels=1", "--set", "commands.script[0].handle=emergency",
                  "--set", "commands.script[1].handle=emergency", "--set", "train.initial_speed_kmh=61",
                  "--vary", "train.initial_speed_kmh=60.5:63", "--minimize", "time_to_60_kmh", "--trials", 10,
                  "--jobs", 2, "--out", out, timeout=300)
    assert res.returncode == 0, res.stderr
    df = trials(out)
    done, failed = df[df["state"] == "complete"], df[df["state"] == "fail"]
    assert len(done) >= 3 and len(failed) >= 1, df[["train.initial_speed_kmh", "state"]]
    assert failed["error"].str.contains("speeds.kmh_60.after_s has no value").all()
    assert failed["train.initial_speed_kmh"].min() > done["train.initial_speed_kmh"].max()
    ordered = done.sort_values("train.initial_speed_kmh")["speeds.kmh_60.after_s"].tolist()
    assert all(a < b for a, b in zip(ordered, ordered[1:]))
    best = done.loc[done["speeds.kmh_60.after_s"].idxmin()]
    assert best["train.initial_speed_kmh"] < 60.5 + 0.2 * 2.5


@pytest.mark.parametrize("args, words", [
    (["--vary", "brake.eot_dlay_s=1:2", "--minimize", "lead.distance_m"], "unknown key brake.eot_dlay_s"),
    (["--vary", "commands.script[5].t_s=1:2", "--minimize", "lead.distance_m"], "no item [5]"),
    (["--vary", "brake.eot_delay_s=1:90", "--minimize", "lead.distance_m"], "brake.eot_delay_s: 90.0 is out of range"),
    (["--vary", "brake.eot_delay_s=2:1", "--minimize", "lead.distance_m"], "LO 2 is not below HI 1"),
    (["--vary", "brake.eot_delay_s=0:2:log", "--minimize", "lead.distance_m"], "a log range must lie above 0"),
    (["--vary", "brake.submodels=1:4", "--minimize", "lead.distance_m"], "takes an integer: write 1:4:int"),
    (["--vary", "brake.eot_delay_s=1:2", "--minimize", "couplers.largest_compresion.kn"],
     "couplers.largest_compresion.kn: not a report value (did you mean couplers.largest_compression.kn"),
    (["--vary", "brake.eot_delay_s=1:2", "--minimize", "lead.distance_m", "--constraint", "lead.max_speed_kmh=<80"],
     "--constraint 'lead.max_speed_kmh=<80': does not parse"),
    (["--vary", "brake.eot_delay_s=1:2", "--minimize", "lead.distance_m", "--trials", "0"], "--trials 0"),
    (["--vary", "brake.eot_delay_s=1:2"], "give at least one --minimize"),
    (["--minimize", "lead.distance_m"], "give at least one --vary"),
])
def test_bad_input_is_refused_before_any_trial_runs(tmp_path, capsys, args, words):
    out = tmp_path / "never"
    code = cli.main(["optimize", str(SMALL), *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and words in err and err.startswith("heavyhaul optimize: ") and len(err.splitlines()) == 1
    assert not out.exists()


def test_a_rerun_with_another_problem_is_refused(monotone, capsys):
    out, _ = monotone
    code = cli.main(["optimize", str(SMALL), *SHORT, *SPEED, "--minimize", "lead.final_speed_kmh", "--out", str(out)])
    assert code == 2 and "holds another study" in capsys.readouterr().err
    code = cli.main(["optimize", str(SMALL), *SHORT, *SPEED, "--minimize", "lead.distance_m", "--seed", "7",
                     "--out", str(out)])
    assert code == 2 and "holds a study of --seed 1, not 7" in capsys.readouterr().err
