"""``heavyhaul optimize``: the values of a scenario (``--vary``, any scenario key) that minimize or maximize report
values (``--minimize``, ``--maximize``) under constraints on others (``--constraint``), searched with Optuna: TPE
for one objective, NSGA-II for several, each case run by the sweep's machinery (``trial_runner``).

The study lives in ``OUT/study.journal`` (Optuna's journal storage: an append-only file that several processes,
here or on machines sharing the directory, write to under a lock), so a rerun with the same ``--out`` resumes it
and several ``heavyhaul optimize`` processes share one study. A trial's values are drawn by a sampler seeded with
the study's seed and the trial's number, from the trials before it, ``batch`` trials at a time (the trials of a
batch see the ones asked before them as running); so the same seed and batch give the same trials, however the
study was stopped and resumed. A trial left running by a process that is gone (killed: its lock in
``OUT/workers/`` is free) is taken over by the next process and its case run again (or read, when it ended);
no finished trial runs twice. A process takes over and asks trials under the study's claim lock
(``OUT/workers/claim.lock``), so no other sees a trial before its worker is named in it.

The first trial is the scenario's own handling when every varied value of the scenario lies in its range: the
gain of the best trial is told against it.

Layout of ``OUT`` (beside the sweep's ``cases/``)::

    study.json       what the study is (scenario, values, objectives, constraints, seed, batch): a rerun with other
                     ones is refused
    study.journal    the Optuna study
    trials.parquet   every trial: number, state, the values, the objectives, the constraints' violations, the
                     outputs, the error of a failed one (``results.trials_table``)
    best.yaml        one objective: the best feasible trial's scenario, runnable as it is
    pareto.csv, pareto/trial_NNNN.yaml   several objectives: the feasible Pareto set, a scenario each
    study.html       the page: history, Pareto front, each value's importance, the best case's report linked
    best_report.html the best case's run report
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ros_heavyhaul.analysis.objectives import Constraint, Expression, parse_constraints, parse_expression
from ros_heavyhaul.analysis.optimize_results import outputs_of, progress_line, summary, write_table
from ros_heavyhaul.analysis.search_space import Vary, parse_space
from ros_heavyhaul.analysis.sweep import Case
from ros_heavyhaul.analysis.trial_runner import Result, Runner
from ros_heavyhaul.errors import NoValueError, OptimizeError
from ros_heavyhaul.scenario.schema import load_scenario, value_at

if TYPE_CHECKING:
    import optuna

STUDY = "heavyhaul"


@dataclass(frozen=True)
class Objective:
    direction: str                   # minimize or maximize
    expr: Expression


@dataclass(frozen=True)
class Problem:
    """What is searched: the scenario and its overrides in every case, the values varied, the objectives and the
    constraints."""

    scenario: str
    space: tuple[Vary, ...]
    objectives: tuple[Objective, ...]
    constraints: tuple[Constraint, ...]
    base_sets: tuple[str, ...] = ()

    def case(self, number: int, params: dict[str, Any]) -> Case:
        return Case(number, tuple((v.key, v.text(params[v.key])) for v in self.space))

    def to_json(self) -> dict:
        return {"scenario": self.scenario, "base_sets": list(self.base_sets),
                "space": [v.to_json() for v in self.space],
                "objectives": [[o.direction, o.expr.text] for o in self.objectives],
                "constraints": [c.text for c in self.constraints]}


def make_problem(scenario: str, vary: list[str], objectives: list[tuple[str, str]], constraints: list[str],
                 base_sets: list[str]) -> Problem:
    """The problem the options describe, every part checked (OptimizeError naming what is wrong)."""
    if not objectives:
        raise OptimizeError("give at least one --minimize OUTPUT (or --maximize OUTPUT)")
    objs = tuple(Objective(d, parse_expression(t, f"--{d}")) for d, t in objectives)
    texts = [o.expr.text for o in objs]
    if len(set(texts)) != len(texts):
        raise OptimizeError(f"an objective given twice ({', '.join(texts)})")
    cons = tuple(c for text in constraints for c in parse_constraints(text))
    return Problem(str(Path(scenario).resolve()), tuple(parse_space(vary)), objs, cons, tuple(base_sets))


@dataclass(frozen=True)
class Settings:
    """How the study samples, fixed when it is created: the seed, the trials asked together, TPE's random
    trials before it models, NSGA-II's population."""

    seed: int
    batch: int
    startup: int
    population: int

    def to_json(self) -> dict:
        return {"seed": self.seed, "batch": self.batch, "startup": self.startup, "population": self.population}


def default_settings(seed: int, batch: int, trials: int) -> Settings:
    """TPE draws its first trials at random: a quarter of the study, 4 to 10 (Optuna's default); NSGA-II's
    population a fifth of the study, 4 to 50 (Optuna's default), at least a batch."""
    return Settings(seed, max(batch, 1), max(4, min(10, trials // 4)), max(4, batch, min(50, trials // 5)))


def check_resume(out: Path, problem: Problem, seed: int) -> Settings | None:
    """The settings of the study ``out`` holds (None: none yet); OptimizeError when it holds another problem or
    another seed."""
    p = out / "study.json"
    if not p.exists():
        return None
    old = json.loads(p.read_text())
    if old["settings"]["seed"] != seed:
        raise OptimizeError(f"{out}: holds a study of --seed {old['settings']['seed']}, not {seed}; give another "
                            "--out, or its seed to resume it")
    if old["problem"] != problem.to_json():
        raise OptimizeError(f"{out}: holds another study ({len(old['problem']['space'])} values of "
                            f"{Path(old['problem']['scenario']).name}, objectives "
                            f"{', '.join(t for _, t in old['problem']['objectives'])}); give another --out, or the "
                            "same scenario, values, objectives, constraints and --set to resume it")
    return Settings(**old["settings"])


def baseline(problem: Problem) -> tuple[dict[str, Any] | None, str]:
    """The scenario's own values of the varied keys when each lies in its range (the study's first trial), or
    None and why not."""
    sc = load_scenario(problem.scenario, list(problem.base_sets))
    own: dict[str, Any] = {}
    for v in problem.space:
        value = value_at(sc, v.key)
        if value is None or not v.holds(value):
            return None, f"the scenario's own {v.key} ({value!r}) is not in its range"
        own[v.key] = next(c for c in v.choices if _same(c, value)) if v.kind == "choice" else \
            int(value) if v.kind == "int" else float(value)
    return own, "the scenario's own values"


def _same(choice: str, value: Any) -> bool:
    import yaml
    return bool(yaml.safe_load(choice) == value)


def storage(out: Path) -> Any:
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend
    return JournalStorage(JournalFileBackend(str(out / "study.journal")))


def open_study(problem: Problem, out: Path, settings: Settings) -> optuna.Study:
    """The study in ``out``, created (with the scenario's own values as its first trial, when they are in range)
    if it is not there yet."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    out.mkdir(parents=True, exist_ok=True)
    fresh = not (out / "study.json").exists()
    directions: list[Any] = [o.direction for o in problem.objectives]
    study = optuna.create_study(study_name=STUDY, storage=storage(out), load_if_exists=True, directions=directions)
    if fresh:
        own, _ = baseline(problem)
        if own is not None and not study.trials:
            study.enqueue_trial(own, user_attrs={"baseline": True})
        (out / "study.json").write_text(json.dumps({"problem": problem.to_json(), "settings": settings.to_json()},
                                                   indent=1))
    return study


def sampler(problem: Problem, settings: Settings, number: int) -> Any:
    """The sampler of trial ``number``: seeded by the study's seed and the number, so that it draws the same
    values from the same trials in any process."""
    import numpy as np
    import optuna
    seed = int(np.random.SeedSequence([settings.seed, number]).generate_state(1)[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        if len(problem.objectives) == 1:
            return optuna.samplers.TPESampler(seed=seed, n_startup_trials=settings.startup, multivariate=True,
                                              constant_liar=True)
        return optuna.samplers.NSGAIISampler(seed=seed, population_size=settings.population)


class Worker:
    """This process as one of the study's workers: a lock held in ``OUT/workers/`` while it lives, named in the
    trials it runs, so that another process can tell a trial left by a dead one from one still running."""

    def __init__(self, out: Path, suffix: str = ""):
        self.dir = out / "workers"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.id = f"{socket.gethostname()}-{os.getpid()}{suffix}"        # a suffix: several in one process
        self._fd = open(self.dir / f"{self.id}.lock", "w")      # noqa: SIM115 -- open while the worker lives
        fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)

    def close(self) -> None:
        (self.dir / f"{self.id}.lock").unlink(missing_ok=True)
        self._fd.close()

    @contextlib.contextmanager
    def claiming(self) -> Iterator[None]:
        """Held while this worker takes over trials and asks new ones: the study's lock ``OUT/workers/claim.lock``,
        so that no other process sees a trial between its ask and its worker's name (it would take it for a dead
        worker's and run it too) and no two take over the same trial. The OS frees it if the process dies."""
        with open(self.dir / "claim.lock", "w") as fd:
            fcntl.flock(fd, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(fd, fcntl.LOCK_UN)

    def alive(self, other: str | None) -> bool:
        """Whether the worker ``other`` still holds its lock."""
        if other == self.id:
            return True
        path = self.dir / f"{other}.lock"
        if other is None or not path.exists():
            return False
        with open(path) as fd:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                return True
            fcntl.flock(fd, fcntl.LOCK_UN)
        return False


def _take_over(study: optuna.Study, me: Worker) -> list[int]:
    """The running trials whose worker is gone, now this one's (their numbers)."""
    import optuna
    taken = []
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        if not me.alive(t.user_attrs.get("worker")):
            study._storage.set_trial_user_attr(t._trial_id, "worker", me.id)
            taken.append(t.number)
    return taken


def _complete_params(study: optuna.Study, problem: Problem, settings: Settings,
                     dists: dict[str, optuna.distributions.BaseDistribution], number: int) -> None:
    """A trial taken over from a dead worker that was killed while it was being asked holds only some of its
    values: the ask is replayed (the same sampler, seeded by the trial's number, over the trials finished before it)
    and the missing values written, so the study goes on as one never stopped would."""
    import optuna
    t = next(t for t in study.get_trials(deepcopy=False) if t.number == number)
    missing = [k for k in dists if k not in t.params]
    if not missing:
        return
    fixed = t.system_attrs.get("fixed_params") or {}           # an enqueued trial (the scenario's own values)
    if not all(k in fixed for k in missing):
        replay = optuna.create_study(directions=list(study.directions), sampler=sampler(problem, settings, number))
        for ft in study.get_trials(deepcopy=True):          # what the ask saw: the trials before it (a batch's running)
            if ft.number < number and set(ft.params) == set(dists):
                replay.add_trial(ft)
        fixed = replay.ask(dists).params
    for k in missing:
        study._storage.set_trial_param(t._trial_id, k, dists[k].to_internal_repr(fixed[k]), dists[k])


def run_study(problem: Problem, out: Path, settings: Settings, trials: int, runner: Runner,
              echo: Callable[[str], None]) -> optuna.Study:
    """Run (or resume) the study until it holds ``trials`` trials: batch after batch, each batch's cases at once,
    told in the order of their numbers. Returns the study."""
    study = open_study(problem, out, settings)
    me = Worker(out)
    dists = {v.key: v.distribution() for v in problem.space}
    try:
        while True:
            with me.claiming():
                mine = _take_over(study, me)
                for n in mine:
                    _complete_params(study, problem, settings, dists, n)
                present = len(study.get_trials(deepcopy=False))
                for _ in range(max(0, min(settings.batch - len(mine), trials - present))):
                    study.sampler = sampler(problem, settings, len(study.get_trials(deepcopy=False)))
                    t = study.ask(dists)
                    t.set_user_attr("worker", me.id)
                    mine.append(t.number)
            if not mine:
                break
            by_number = {t.number: t for t in study.get_trials(deepcopy=False)}
            cases = [problem.case(n, by_number[n].params) for n in sorted(mine)]

            def done(case: Case, res: Result) -> None:
                echo(progress_line(problem, case, res, len(study.get_trials(deepcopy=False)), trials))
            results = runner.run(cases, done)
            for c in cases:
                tell(study, problem, by_number[c.index], results[c.index])
            write_table(study, problem, out)
    finally:
        me.close()
    return study


def check_ends(problem: Problem) -> list[tuple[str, tuple[str, ...]]]:
    """(label, overrides) of the cases that take every range to its ends (all low, all high; each choice): checked
    like a sweep's cases before any trial runs."""
    n = max(len(v.ends()) for v in problem.space)
    out = []
    for j in range(n):
        sets = tuple(f"{v.key}={v.ends()[min(j, len(v.ends()) - 1)]}" for v in problem.space)
        label = "with the --vary lows" if j == 0 else "with the --vary highs" if j == 1 else f"with --vary values {j}"
        out.append((label, (*problem.base_sets, *sets)))
    return out


def write_results(study: optuna.Study, problem: Problem, out: Path) -> dict:
    """trials.parquet, the best scenario or the Pareto set's, summary.json, the best case's report and the page;
    returns the summary (``optimize_results.summary``)."""
    from ros_heavyhaul.analysis.html_report import write_run_html
    from ros_heavyhaul.analysis.optimize_page import write_page
    from ros_heavyhaul.analysis.report import build_report
    from ros_heavyhaul.bag.read import read_run

    rows = write_table(study, problem, out)
    info = summary(problem, rows, out)
    first = problem.objectives[0]
    pick = info["best"] or (sorted(info["pareto"], key=lambda r: r[first.expr.text] * (
        1 if first.direction == "minimize" else -1))[0] if info["pareto"] else None)
    link = None
    if pick is not None and pick.get("bag") and (Path(pick["bag"]) / "metadata.yaml").exists():
        data = read_run(pick["bag"])
        write_run_html(data, build_report(data), out / "best_report.html")
        link = "best_report.html"
    info["page"] = str(write_page(study, problem, rows, info, out, link))
    return info


def outcome(problem: Problem, res: Result) -> tuple[list[float] | None, dict[str, float], str]:
    """(the objectives' values, the constraints' violations, why it failed) of a case's result."""
    row, report = res["row"], res["report"]
    if row.get("status") != "completed" or report is None:
        return None, {}, str(row.get("error") or "the case failed")
    try:
        values = [o.expr.value(report) for o in problem.objectives]
        violations = {c.text: c.violation(report) for c in problem.constraints}
    except NoValueError as exc:
        return None, {}, str(exc)
    return values, violations, ""


def tell(study: optuna.Study, problem: Problem, frozen: optuna.trial.FrozenTrial, res: Result) -> None:
    """Record a case's result in its trial: the outputs it read, the constraints' violations, and the objectives'
    values, or the trial failed with its reason."""
    import optuna
    trial = optuna.trial.Trial(study, frozen._trial_id)
    values, violations, error = outcome(problem, res)
    try:
        _record(study, trial, problem, res, values, violations, error)
    except optuna.exceptions.UpdateFinishedTrialError:
        pass          # a trial two resuming workers took over at once: the other recorded it first


def _record(study: optuna.Study, trial: optuna.Trial, problem: Problem, res: Result, values: list[float] | None,
            violations: dict[str, float], error: str) -> None:
    import optuna
    row = res["row"]
    trial.set_user_attr("case", row.get("case"))
    trial.set_user_attr("bag", row.get("bag"))
    trial.set_user_attr("wall_s", row.get("wall_s"))
    trial.set_user_attr("outputs", outputs_of(problem, res))
    if values is None:
        trial.set_user_attr("error", error)
        study.tell(trial, state=optuna.trial.TrialState.FAIL, skip_if_finished=True)
        return
    for name, v in violations.items():
        trial.set_constraint(name, v)
    study.tell(trial, values, skip_if_finished=True)
