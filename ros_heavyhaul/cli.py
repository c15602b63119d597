"""``heavyhaul``: run, report, brake, check, study, play, drive. Each command function returns an exit code."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from ros_heavyhaul.errors import BagError, GraphError, HeavyHaulError, InputError, PlayError, RunError, SweepError
from ros_heavyhaul.scenario.schema import describe_schema
from ros_heavyhaul.scenario.shipped import shipped_scenario
from ros_heavyhaul.scenario.wiring import TOOL_MODULES

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _error(command: str, exc: Exception | str) -> int:
    """The one line a bad input gets, and the usage exit code."""
    print(f"heavyhaul {command}: {exc}", file=sys.stderr)
    return EXIT_USAGE


def _model(scenario: str, sets: list[str] | None, command: str):
    """The checked model of a scenario with its overrides, or None after printing the error that names the
    file and the key."""
    from ros_heavyhaul import api

    try:
        return api.load_model(scenario, sets or [], origin="--set")
    except HeavyHaulError as exc:
        _error(command, exc)
        return None


def _port_free(host: str, port: int) -> bool:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
            return True
        except OSError:                 # in use or not an address of this machine: reported by the caller
            return False


def _run_option_clash(args) -> str:
    """What is wrong with the combination of run options ('' when nothing)."""
    if args.threads is not None and (not args.inproc or args.threads < 1):
        return "--threads N (N >= 1) goes with --inproc"
    if args.keep_split and not args.inproc:
        return "--keep-split goes with --inproc (the node graph always runs the scenario's split)"
    if args.inproc and (args.only_nodes or args.remote_nodes):
        return "--only-nodes / --remote-nodes split the graph over hosts; not with --inproc"
    return ""


def _rate(text: str | None) -> float | None:
    """--rate R checked: a number >= 0 (None when not given); InputError naming what is wrong with it."""
    from ros_heavyhaul.scenario.params import as_number

    if text is None:
        return None
    value = as_number(text)
    rate = value if isinstance(value, float) else math.nan
    if not math.isfinite(rate) or rate < 0:
        why = "below 0" if rate < 0 else "not a number"
        raise InputError(f"--rate {text}: {why}; give R >= 0 (simulated seconds per wall second: 1 real time, "
                         "0.5 half speed, 0 as fast as the machine runs)")
    return rate


def _run_sets(args) -> list[str] | None:
    """The run's overrides: --commands-from's recorded commands first (replacing the script and the notch
    table), then every --set, then --rate; None after printing why the bag cannot give its commands or what is
    wrong with the rate."""
    sets = list(args.set or [])
    try:
        rate = _rate(args.rate)
    except InputError as exc:
        _error("run", exc)
        return None
    if rate is not None:
        sets.append(f"schedule.rate={rate!r}")
    if not args.commands_from:
        return sets
    from ros_heavyhaul.bag.read import recorded_script
    try:
        script = recorded_script(args.commands_from)
    except BagError as exc:
        _error("run", f"--commands-from: {exc}")
        return None
    return [f"commands.script={json.dumps(script)}", "commands.controls_csv=''", "commands.wait_for_user=false", *sets]


def cmd_run(args) -> int:
    from ros_heavyhaul import api
    from ros_heavyhaul.analysis.report import report_bag
    from ros_heavyhaul.analysis.report_tables import format_tables
    from ros_heavyhaul.bag.recording import default_bag

    sets = _run_sets(args)
    if sets is None:
        return EXIT_USAGE
    if args.foxglove is not None and args.foxglove and not _port_free(args.foxglove_host, args.foxglove):
        return _error("run", f"--foxglove: cannot serve on {args.foxglove_host}:{args.foxglove} (in use, or not an "
                      "address of this machine)")
    model = _model(args.scenario, sets, "run")
    if model is None:
        return EXIT_USAGE
    clash = _run_option_clash(args)
    if clash:
        return _error("run", clash)
    only = _patterns(args.only_nodes)
    bag = None if only else (Path(args.bag) if args.bag else default_bag(model.name, args.out))
    if args.inproc and not args.keep_split:   # one brake sub-model per thread: the fastest exact split here
        model = api.fastest_split(model, args.threads)
    live = (args.foxglove_host, args.foxglove) if args.foxglove is not None else None

    def announce() -> None:
        mode = "in one process" if args.inproc else "through the node graph"
        pace = f", held to {model.timing.rate:g} x real time" if model.timing.rate > 0 else ""
        print(f"running {model.name} ({model.consist.n_vehicles} vehicles, {model.n_submodels} brake sub-models, "
              f"{model.timing.n_rounds * model.timing.dt_ns * 1e-9:g} s, exchange {model.timing.dt_ns / 1e6:g} ms) "
              f"{mode}{pace}", file=sys.stderr)
        if live:
            print(f"live view: ws://{live[0]}:{live[1]} (Foxglove: Open connection > Foxglove WebSocket; "
                  "layout docs/foxglove/heavyhaul_layout.json)", file=sys.stderr)
    try:
        out = api.execute(model, bag, mode="inproc" if args.inproc else "graph", quiet=args.quiet, live=live,
                          threads=args.threads, split="scenario", only=only, remote=_patterns(args.remote_nodes),
                          announce=announce)
    except InputError as exc:                  # the bag exists, the graph cannot start: nothing ran
        return _error("run", exc)
    except Exception as exc:                   # a bug: the bag is closed as "failed" all the same; its traceback follows
        print(f"heavyhaul run: failed: {type(exc).__name__}: {exc}; the bag {bag} keeps what was complete",
              file=sys.stderr)
        raise
    if only:                                   # this host's share of a multi-host graph: no bag here
        print(f"heavyhaul run: nodes {', '.join(out.nodes)} {out.status} (the bag is on the host that runs the "
              "coordinator)", file=sys.stderr)
        return EXIT_OK if out.status.completed else EXIT_FAILED
    if not out.status.completed:
        print(f"heavyhaul run: {out.status}", file=sys.stderr)
    if out.bag is None or not out.bag_written:
        print(f"heavyhaul run: no bag was written at {bag}", file=sys.stderr)
        return EXIT_FAILED
    rep = report_bag(out.bag)
    if args.json:
        Path(args.json).write_text(rep.to_json())
    print(format_tables(rep))
    if out.stats.get("ms_per_round"):
        s = out.stats
        print(f"\nlockstep: {s['rounds_completed']} rounds, {s['ms_per_round']:.2f} ms per round "
              f"({s['lockstep_nodes']} lockstep nodes + coordinator + recorder)")
    print(f"\nbag: {out.bag}")
    return EXIT_OK if out.status.completed else EXIT_FAILED


def _patterns(text: str | None) -> list[str] | None:
    return [p.strip() for p in text.split(",") if p.strip()] if text else None


def cmd_report(args) -> int:
    from ros_heavyhaul.analysis.collection import is_collection
    from ros_heavyhaul.analysis.report import build_report
    from ros_heavyhaul.analysis.report_plots import write_plots
    from ros_heavyhaul.analysis.report_tables import format_tables
    from ros_heavyhaul.bag.read import read_run

    target = Path(args.bag)
    if target.is_dir() and is_collection(target):
        return _report_collection(args, target)
    try:
        data = read_run(args.bag)
    except BagError as exc:
        return _error("report", exc)
    rep = build_report(data)
    print(format_tables(rep))
    if rep.run["missing"]:
        print(f"heavyhaul report: {args.bag}: {rep.run['missing']}", file=sys.stderr)
    if args.json:
        Path(args.json).write_text(rep.to_json())
        print(f"\nreport: {args.json}")
    if args.plots:
        for p in write_plots(data, Path(args.plots)):
            print(f"plot: {p}")
    if args.parquet:
        from ros_heavyhaul.analysis.frames import write_parquet
        paths = write_parquet(data, rep, args.parquet)
        print(f"parquet: {len(paths) - 2} tables, report.json and meta.json in {args.parquet}")
    if args.html:
        from ros_heavyhaul.analysis.html_report import write_run_html
        print(f"html: {write_run_html(data, rep, Path(args.html))}")
    return EXIT_OK


def _report_collection(args, out: Path) -> int:
    """``heavyhaul report DIR`` of a sweep (sweep.json) or a study family (comparison.json): its table, and with
    --html one page of every case."""
    from ros_heavyhaul.analysis.collection import collection_table, read_collection

    if args.json or args.plots or args.parquet:
        return _error("report", "--json, --plots and --parquet take one bag; of a sweep or study directory only "
                      "--html")
    c = read_collection(out)
    print(f"{c.kind} {out}: {len(c.rows)} cases")
    print()
    print(collection_table(c))
    if args.html:
        from ros_heavyhaul.analysis.collection import collection_runs
        from ros_heavyhaul.analysis.html_report import write_collection_html
        cases, missing = collection_runs(c)
        if missing:
            print(f"\nno readable bag for {', '.join(missing)}")
        print(f"\nhtml: {write_collection_html(c.title, c.rows, cases, Path(args.html), c.axes)} "
              f"({len(cases)} bags read)")
    return EXIT_OK


def cmd_check(args) -> int:
    if args.schema:
        print(describe_schema())
        return EXIT_OK
    if args.ranges and not args.params:
        print("heavyhaul check: --ranges goes with --params", file=sys.stderr)
        return EXIT_USAGE
    if args.params:
        from ros_heavyhaul.scenario.params import describe_params, describe_ranges
        print(describe_ranges() if args.ranges else describe_params())
        return EXIT_OK
    if args.vehicles:
        from ros_heavyhaul import api
        from ros_heavyhaul.scenario.catalog import describe_catalog, load_catalog
        try:
            files = tuple(api.load_scenario(args.scenario, args.set, origin="--set").train.vehicle_files) \
                if args.scenario else ()
            print(describe_catalog(load_catalog(files)))
        except HeavyHaulError as exc:
            return _error("check", exc)
        return EXIT_OK
    if not args.scenario:
        return _error("check", "give a SCENARIO (or --schema, --params, --vehicles)")
    model = _model(args.scenario, args.set, "check")
    if model is None:
        return EXIT_USAGE
    print(f"{args.scenario}: ok ({model.name}: {model.consist.n_vehicles} vehicles, "
          f"{len(model.consist.wagon_vehicles)} wagons, {model.n_submodels} brake sub-models, "
          f"{model.timing.n_rounds} rounds of {model.timing.dt_ns / 1e6:g} ms)")
    return EXIT_OK


def cmd_brake(args) -> int:
    from ros_heavyhaul.graph import domains
    from ros_heavyhaul.graph.launcher import graph_env

    runs = [r for r in domains.live_runs() if r.get("kind", "run") == "run"]     # players take no commands
    if args.domain is not None:
        runs = [r for r in runs if r["domain_id"] == args.domain]
    if args.list:
        for r in runs:
            print(f"domain {r['domain_id']}: {r['scenario']} (pid {r['pid']}), bag {r['bag']}")
        return EXIT_OK
    if not runs:
        print("heavyhaul brake: no running heavyhaul graph found on this machine"
              + (f" in domain {args.domain}" if args.domain is not None else ""), file=sys.stderr)
        return EXIT_FAILED
    if len(runs) > 1:
        print("heavyhaul brake: several runs are live; choose one with --domain: "
              + ", ".join(f"{r['domain_id']} ({r['scenario']})" for r in runs), file=sys.stderr)
        return EXIT_USAGE
    run = runs[0]
    env = graph_env(run["domain_id"], run.get("network", "localhost"), Path(run["run_dir"]) / "ros_log")
    cmd = [sys.executable, "-m", TOOL_MODULES["brake"], args.handle, "--reduction-kpa", str(args.reduction_kpa),
           "--traction", str(args.traction), "--electric-brake", str(args.electric_brake)]
    return subprocess.call(cmd, env=env)


DESK_RATE_HZ = 10.0       # the desk's screen moves with the states the graph publishes: at least this often


def _drive_sets(args, rate: float) -> list[str]:
    """A drive's overrides: the user's, then the scenario's script, notch table and driver policy replaced by the
    person's commands, the run paced."""
    return [*(args.set or []), "commands.script=[]", "commands.controls_csv=''", "commands.wait_for_user=false",
            "driver.policy=''", f"schedule.rate={rate!r}"]


def _desk_rates(model) -> list[str]:
    """Overrides that raise the recording rate of the topics the desk shows to DESK_RATE_HZ (what the graph
    publishes of them is what the bag keeps)."""
    from ros_heavyhaul.bag.recording import recording_rates
    from ros_heavyhaul.scenario.wiring import LOCO_STATE, TRAIN_STATE, brake_topic

    rates, default_hz = recording_rates(model)
    shown = [TRAIN_STATE, LOCO_STATE, *(brake_topic(j) for j in range(1, model.n_submodels + 1))]
    low = {t: DESK_RATE_HZ for t in shown if rates.get(t, default_hz) < DESK_RATE_HZ}
    if not low:
        return []
    return [f"recording.topic_rates_hz={json.dumps({**model.recording.topic_rates_hz, **low})}"]


def cmd_drive(args) -> int:
    """The driver's desk: the scenario through the node graph paced to the wall clock, its script replaced by the
    person's commands from the keys (or a gamepad on /joy), the report and the summary against the limits at the
    end."""
    from ros_heavyhaul.graph.controls import keys_text

    if args.keys:
        print("heavyhaul drive: the desk's keys\n" + keys_text())
        return EXIT_OK
    if not args.scenario:
        return _error("drive", "give a SCENARIO (or --keys)")
    try:
        rate = _rate(args.rate)
    except InputError as exc:
        return _error("drive", exc)
    joy = None
    if args.joy is not None:
        from ros_heavyhaul.graph.joy_mapping import DEFAULT_MAPPING, load_mapping
        joy = Path(args.joy) if args.joy else DEFAULT_MAPPING
        try:
            load_mapping(joy)
        except HeavyHaulError as exc:
            return _error("drive", f"--joy: {exc}")
    sets = _drive_sets(args, 1.0 if rate is None else rate)
    model = _model(args.scenario, sets, "drive")
    if model is None:
        return EXIT_USAGE
    raise_rates = _desk_rates(model)
    if raise_rates:
        model = _model(args.scenario, [*sets, *raise_rates], "drive")
        if model is None:
            return EXIT_USAGE
    if not (sys.stdin.isatty() and sys.stdout.isatty()):
        return _error("drive", "the desk needs a terminal (stdin and stdout are not one); to send commands into a "
                      "run from a script, use heavyhaul run with commands.wait_for_user and heavyhaul brake")
    return _drive(model, args, joy)


def _drive(model, args, joy: Path | None) -> int:
    from ros_heavyhaul import api
    from ros_heavyhaul.analysis.drive_summary import limits_summary
    from ros_heavyhaul.analysis.report import report_bag
    from ros_heavyhaul.analysis.report_tables import format_tables
    from ros_heavyhaul.bag.recording import default_bag
    from ros_heavyhaul.graph.desk_process import DeskProcess

    bag = Path(args.bag) if args.bag else default_bag(model.name)
    desk = DeskProcess(joy, title=f"heavyhaul drive {model.name}")
    try:
        out = api.execute(model, bag, mode="graph", quiet=True, companion=desk)
        if not desk.hung_up:
            desk.run_ended(out.status)
    except InputError as exc:
        return _error("drive", exc)
    finally:
        desk.close()
    if desk.hung_up:                   # nobody to print to: the bag holds the run and its status
        return EXIT_FAILED
    if not out.bag_written:
        print(f"heavyhaul drive: no bag was written at {bag} ({out.status})", file=sys.stderr)
        return EXIT_FAILED
    rep = report_bag(bag)
    print(format_tables(rep))
    print()
    print(limits_summary(rep))
    print(f"\nrun: {out.status}\nbag: {bag} (replay: heavyhaul run {args.scenario} --commands-from {bag})")
    return EXIT_OK if out.status.completed else EXIT_FAILED


def cmd_play(args) -> int:
    """The bag published again on a live graph: checked here (no ROS in this process), played by the player
    node in its own ROS domain (locked like a run's, so it never crosses another run) or the given one."""
    import tempfile

    from ros_heavyhaul.bag.playback import select
    from ros_heavyhaul.graph import domains
    from ros_heavyhaul.graph.launcher import graph_env

    if args.rate < 0:
        print(f"heavyhaul play: --rate {args.rate:g}: give a factor >= 0 (0: as fast as delivery allows)",
              file=sys.stderr)
        return EXIT_USAGE
    try:
        sel = select(args.bag, args.topics, args.start, args.end)
    except PlayError as exc:
        print(f"heavyhaul play: {exc}", file=sys.stderr)
        return EXIT_USAGE
    lease = None
    if args.domain is None:
        try:
            lease = domains.acquire()
        except GraphError as exc:
            print(f"heavyhaul play: {exc}", file=sys.stderr)
            return EXIT_FAILED
        lease.publish_info({"kind": "play", "scenario": "", "bag": str(args.bag), "run_dir": "",
                            "network": "localhost"})
    domain = args.domain if lease is None else lease.domain_id
    print(f"playing {args.bag}: {len(sel.topics)} topics and /clock, {(sel.end_ns - sel.start_ns) * 1e-9:g} s "
          f"at rate {args.rate:g} on ROS domain {domain} (localhost; ROS_DOMAIN_ID={domain} to listen)",
          file=sys.stderr)
    cmd = [sys.executable, "-m", TOOL_MODULES["play"], "--bag", str(args.bag), "--rate", str(args.rate),
           "--delay", str(args.delay)]
    if args.topics:
        cmd += ["--topics", *args.topics]
    for flag, value in (("--start", args.start), ("--end", args.end), ("--foxglove", args.foxglove),
                        ("--wait-subscribers", args.wait_subscribers),
                        ("--summary-json", args.summary_json)):
        if value is not None:
            cmd += [flag, str(value)]
    if args.foxglove is not None:
        cmd += ["--foxglove-host", args.foxglove_host]
    if args.loop:
        cmd.append("--loop")
    try:
        with tempfile.TemporaryDirectory(prefix="heavyhaul_play_") as logs:
            return subprocess.call(cmd, env=graph_env(domain, "localhost", Path(logs)))
    except KeyboardInterrupt:          # the player got the terminal's Ctrl-C too and stops on its own
        return 130
    finally:
        if lease is not None:
            lease.release()


def _jobs(args, graph: bool) -> int:
    import os
    cores = os.cpu_count() or 1
    return args.jobs or (max(cores // 4, 1) if graph else cores)      # a graph run takes about 4 cores


def cmd_sweep(args) -> int:
    """The scenario over a grid of overrides (or listed cases): every case checked first, then run one per
    process, resumable, one row per case in OUT/sweep.csv, sweep.json and sweep.parquet."""
    from ros_heavyhaul.analysis.cases import CaseSpec, check_cases
    from ros_heavyhaul.analysis.sweep import csv_cases, grid_cases, run_sweep
    from ros_heavyhaul.bag.recording import default_bag

    base = list(args.set or [])
    try:
        if bool(args.grid) == bool(args.cases):
            raise SweepError("give --grid KEY=V1,V2,... (one or more) or --cases FILE.csv, not both")
        cases = grid_cases(args.grid) if args.grid else csv_cases(args.cases)
        check_cases(CaseSpec(c.name, Path(args.scenario), (*base, *c.sets())) for c in cases)
    except HeavyHaulError as exc:
        return _error("sweep", exc)
    out = Path(args.out) if args.out else default_bag("sweep_" + Path(args.scenario).stem)
    rows = run_sweep(args.scenario, cases, out, base_sets=base, jobs=_jobs(args, args.graph),
                     scheduler=args.scheduler, graph=args.graph)
    failed = [r for r in rows if r["status"] != "completed"]
    print(f"{len(rows) - len(failed)} of {len(rows)} cases completed; table: {out / 'sweep.csv'} (and sweep.json, "
          f"sweep.parquet); bags in {out / 'cases'}")
    for r in failed:
        print(f"  {r['case']} failed: {r.get('error', '')}", file=sys.stderr)
    return EXIT_FAILED if failed else EXIT_OK


def cmd_sensitivity(args) -> int:
    """The scenario over a design of its parameters' ranges (Morris or Sobol), every case through the sweep
    machinery, resumable; the indices of each output in OUT/sensitivity.csv, the cases in OUT/cases.parquet."""
    from ros_heavyhaul.analysis import sensitivity as sens
    from ros_heavyhaul.analysis.cases import CaseSpec, check_cases
    from ros_heavyhaul.bag.recording import default_bag
    from ros_heavyhaul.scenario.params import in_force

    model = _model(args.scenario, args.set, "sensitivity")
    if model is None:
        return EXIT_USAGE
    values = sens.in_force_values(in_force(model.params, model.solver), dict(model.scenario_data))
    base = list(args.set or [])
    try:
        outputs = list(args.outputs or sens.DEFAULT_OUTPUTS)
        for o in outputs:
            sens.output_path(o)
        names = sens.select_parameters(args.params, values)
        design = sens.make_design(args.method, names, args.n, args.seed)
        out = Path(args.out) if args.out else default_bag(f"sensitivity_{Path(args.scenario).stem}")
        sens.check_resume(out, design)
        check_cases(CaseSpec(c.name, Path(args.scenario), (*base, *c.sets())) for c in design.cases())
    except HeavyHaulError as exc:
        return _error("sensitivity", exc)
    print(f"sensitivity of {', '.join(outputs)} to {len(names)} parameters: {args.method}, "
          f"{sens.cases_per_design(design)} cases, out {out}", file=sys.stderr)
    summary = sens.run_analysis(args.scenario, design, outputs, out, base_sets=base, jobs=_jobs(args, False),
                                scheduler=args.scheduler)
    print((out / "sensitivity.txt").read_text().rstrip())
    print(f"\ntable: {out / 'sensitivity.csv'}; cases: {out / 'cases.parquet'}; plots: {out / 'plots'}")
    if summary["failed"]:
        print(f"heavyhaul sensitivity: {summary['failed']} of {summary['cases']} cases failed (see "
              f"{out / 'sweep.csv'}); the analysis left them out as the table says", file=sys.stderr)
    return EXIT_OK


def cmd_optimize(args) -> int:
    """The scenario values (--vary) that minimize or maximize report values under constraints: an Optuna study in
    OUT/study.journal, every trial a case of the sweep's machinery, resumable; every input checked first."""
    from ros_heavyhaul.analysis import optimize as opt
    from ros_heavyhaul.analysis.cases import CaseSpec, check_cases
    from ros_heavyhaul.analysis.trial_runner import Runner
    from ros_heavyhaul.bag.recording import default_bag
    from ros_heavyhaul.errors import OptimizeError

    base = list(args.set or [])
    if _model(args.scenario, base, "optimize") is None:
        return EXIT_USAGE
    try:
        if args.trials < 1:
            raise OptimizeError(f"--trials {args.trials}: give 1 or more")
        if args.jobs is not None and args.jobs < 1:
            raise OptimizeError(f"--jobs {args.jobs}: give 1 or more")
        problem = opt.make_problem(args.scenario, args.vary or [], args.objectives or [], args.constraint or [], base)
        out = Path(args.out) if args.out else default_bag(f"optimize_{Path(args.scenario).stem}")
        settings = opt.check_resume(out, problem, args.seed)
        check_cases(CaseSpec(label, Path(args.scenario), sets) for label, sets in opt.check_ends(problem))
    except HeavyHaulError as exc:
        return _error("optimize", exc)
    try:
        with Runner(args.scenario, out, base, _jobs(args, False), args.scheduler) as runner:
            settings = settings or opt.default_settings(args.seed, runner.slots(), args.trials)
            print(f"optimize {', '.join(f'{o.direction} {o.expr.text}' for o in problem.objectives)} over "
                  f"{len(problem.space)} values: {args.trials} trials, {settings.batch} at a time "
                  + (f"on the Dask cluster at {args.scheduler}" if args.scheduler else "on this machine")
                  + f", out {out}", file=sys.stderr)
            study = opt.run_study(problem, out, settings, args.trials, runner,
                                  lambda line: print(line, file=sys.stderr))
            info = opt.write_results(study, problem, out)
    except KeyboardInterrupt:
        print(f"heavyhaul optimize: interrupted; rerun the same command to resume ({out})", file=sys.stderr)
        return 130
    print(info["text"])
    print(f"\ntrials: {out / 'trials.parquet'}; page: {info['page']}")
    return EXIT_OK if info["best"] is not None or info["pareto"] else EXIT_FAILED


def cmd_study(args) -> int:
    from ros_heavyhaul.analysis.cases import CaseSpec, check_cases
    from ros_heavyhaul.analysis.study import FAMILIES, conditions, run_family, run_over, summarize
    from ros_heavyhaul.bag.recording import default_bag
    from ros_heavyhaul.scenario.schema import suggest

    family = FAMILIES[args.family]
    names = args.cases.split(",") if args.cases else list(family)
    unknown = [n for n in names if n not in family]
    if unknown:
        return _error("study", f"{', '.join(unknown)} not in family {args.family} ({suggest(unknown[0], family)}"
                      f"cases: {', '.join(family)})")
    base = list(args.set or [])
    try:
        combos = conditions(args.over or [])
        # every case under every condition checked (with the overrides) before anything starts
        check_cases(CaseSpec(n, shipped_scenario(n), (*base, *(f"{k}={v}" for k, v in combo)))
                    for combo in combos for n in names)
    except HeavyHaulError as exc:
        return _error("study", exc)
    out = Path(args.out) if args.out else default_bag(f"study_{args.family}")
    if out.exists() and any(out.iterdir()):
        return _error("study", f"{out} is not empty; not overwriting")
    if args.over:
        try:
            text = run_over(args.family, names, out, combos, sets=base, inproc=args.inproc, jobs=args.jobs)
        except RunError as exc:
            print(f"heavyhaul study: {exc}", file=sys.stderr)
            return EXIT_FAILED
        print()
        print(text)
        print(f"\n{out / 'robustness.md'}")
        return EXIT_OK
    results = run_family(args.family, out, inproc=args.inproc, jobs=args.jobs, sets=base, cases=names)
    failed = [r for r in results if r.returncode != 0]
    for r in failed:
        print(f"heavyhaul study: {r.name} failed (exit {r.returncode}); its log: {out / (r.name + '.log')}\n"
              f"{r.stderr_tail}", file=sys.stderr)
    done = [r.name for r in results if (r.bag / "metadata.yaml").exists()]
    if not done:
        return EXIT_FAILED
    table, plots = summarize(args.family, out, done, plots=not args.no_plots)
    print()
    print(table)
    for p in plots:
        print(f"plot: {p}")
    print(f"\ntable: {out / 'comparison.md'} (and comparison.json, comparison.parquet); bags in {out}")
    return EXIT_FAILED if failed else EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    from ros_heavyhaul.analysis.sensitivity import METHODS
    from ros_heavyhaul.analysis.study import FAMILIES
    from ros_heavyhaul.physics.commands import Handle

    p = argparse.ArgumentParser(prog="heavyhaul", description="heavy-haul train brake + dynamics simulator")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scenario (node graph by default)")
    r.add_argument("scenario")
    r.add_argument("--out", help="directory for the bag (default bags/)")
    r.add_argument("--bag", help="exact bag directory to write")
    r.add_argument("--inproc", action="store_true", help="run every component in this process")
    r.add_argument("--threads", type=int, metavar="N", help="--inproc: threads for the brake sub-models beside the "
                   "run's own (default: the count setup measured fastest here, else one fewer than the cores; the "
                   "numbers do not depend on it)")
    r.add_argument("--keep-split", action="store_true", help="--inproc: split the brake as the scenario does (as "
                   "the node graph runs it), not one sub-model per thread (the fastest here; the same numbers)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scenario value")
    r.add_argument("--json", help="also write the JSON report here")
    r.add_argument("--quiet", action="store_true", help="no progress line")
    r.add_argument("--rate", metavar="R", help="hold the simulated time to R x wall time (1 real time, 0.5 half "
                   "speed, 0 as fast as possible: the default, or the scenario's schedule.rate); the numbers do not "
                   "depend on it")
    r.add_argument("--commands-from", metavar="BAG", help="drive the run with the commands a recorded run had in "
                   "force (scripted or sent with `heavyhaul brake`), instead of the scenario's")
    r.add_argument("--foxglove", type=int, nargs="?", const=8765, metavar="PORT",
                   help="serve the recorded topics live to the Foxglove app over WebSocket (default port 8765)")
    r.add_argument("--foxglove-host", default="127.0.0.1", help="address the live view binds (0.0.0.0: all)")
    r.add_argument("--remote-nodes", metavar="PATTERNS", help="multi-host: these lockstep nodes (comma-separated "
                   "shell patterns, e.g. 'brake_*') run on another host, started there with --only-nodes; this host "
                   "runs the rest, the coordinator and the recorder (needs graph.network=subnet, graph.domain_id)")
    r.add_argument("--only-nodes", metavar="PATTERNS", help="multi-host: start only these lockstep nodes here "
                   "(the other host runs the coordinator and keeps the bag); ends with that run")
    r.set_defaults(func=cmd_run)
    rp = sub.add_parser("report", help="report of a recorded bag (or, with --html, of a sweep or study directory)")
    rp.add_argument("bag", help="a run's bag directory, or a sweep's --out or a study family's directory")
    rp.add_argument("--json")
    rp.add_argument("--plots", help="write PNG plots into this directory")
    rp.add_argument("--parquet", metavar="DIR", help="write the run's tables as Parquet files (one per table: "
                    "wagons_brake_pipe, couplers, train, ...) with report.json and meta.json into DIR")
    rp.add_argument("--html", metavar="FILE", help="write a self-contained HTML report (interactive plots, tables, "
                    "provenance; opens with no network); BAG may also be a sweep or a study family directory")
    rp.set_defaults(func=cmd_report)
    c = sub.add_parser("check", help="validate a scenario")
    c.add_argument("scenario", nargs="?")
    c.add_argument("--set", action="append", metavar="KEY=VALUE")
    c.add_argument("--schema", action="store_true", help="print the scenario format")
    c.add_argument("--vehicles", action="store_true", help="print the vehicle types and draft gears of the catalog "
                   "(and of the SCENARIO's train.vehicle_files, when one is given), with their sources")
    c.add_argument("--params", action="store_true", help="print every physics parameter a scenario's params "
                   "section can set, with its default (sources: ros_heavyhaul/physics/parameters.py)")
    c.add_argument("--ranges", action="store_true", help="with --params: the parameters with a plausible range "
                   "(low, high, basis), the ones `heavyhaul sensitivity` varies")
    c.set_defaults(func=cmd_check)
    b = sub.add_parser("brake", help="publish a driver command into a running graph")
    b.add_argument("handle", nargs="?", default="lap", choices=Handle.names())
    b.add_argument("--reduction-kpa", type=float, default=50.0)
    b.add_argument("--traction", type=float, default=0.0)
    b.add_argument("--electric-brake", type=float, default=0.0)
    b.add_argument("--domain", type=int, help="the run's ROS domain (when several runs are live)")
    b.add_argument("--list", action="store_true", help="list live runs")
    b.set_defaults(func=cmd_brake)
    dr = sub.add_parser("drive", help="drive a scenario from a desk in the terminal, paced to the wall clock "
                        "(keys, or a gamepad on /joy)")
    dr.add_argument("scenario", nargs="?")
    dr.add_argument("--rate", metavar="R", help="simulated seconds per wall second (default 1: real time)")
    dr.add_argument("--bag", help="exact bag directory to write (default bags/NAME_DATE)")
    dr.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scenario value")
    dr.add_argument("--joy", nargs="?", const="", metavar="MAPPING.yaml", help="also take the controls from "
                    "sensor_msgs/Joy on /joy (joy_node), mapped by this file (default: the shipped gamepad mapping, "
                    "ros_heavyhaul/graph/data/joy_gamepad.yaml)")
    dr.add_argument("--keys", action="store_true", help="list the desk's keys")
    dr.set_defaults(func=cmd_drive)
    pl = sub.add_parser("play", help="publish a recorded bag on a live ROS 2 graph, with /clock")
    pl.add_argument("bag")
    pl.add_argument("--rate", type=float, default=1.0, help="simulation seconds per wall second (0: as fast as "
                    "reliable delivery allows)")
    pl.add_argument("--topics", nargs="+", metavar="TOPIC", help="only these topics (default: all)")
    pl.add_argument("--start", type=float, help="first simulation time to play [s]")
    pl.add_argument("--end", type=float, help="last simulation time to play [s]")
    pl.add_argument("--loop", action="store_true", help="play again from --start until Ctrl-C")
    pl.add_argument("--domain", type=int, help="ROS domain to publish in (default: a free one, printed)")
    pl.add_argument("--delay", type=float, default=1.0, help="wall seconds between creating the publishers and "
                    "the first message, for running subscribers to match (default 1)")
    pl.add_argument("--wait-subscribers", type=int, metavar="N", help="after --delay, also wait until every "
                    "topic with messages to play has N matched subscriptions (your nodes), however long it takes")
    pl.add_argument("--foxglove", type=int, nargs="?", const=8765, metavar="PORT",
                    help="also serve the played topics to the Foxglove app over WebSocket (default port 8765)")
    pl.add_argument("--foxglove-host", default="127.0.0.1", help="address the live view binds (0.0.0.0: all)")
    pl.add_argument("--summary-json", help=argparse.SUPPRESS)
    pl.set_defaults(func=cmd_play)
    sw = sub.add_parser("sweep", help="run a scenario over a grid of overrides, one case per process, resumable")
    sw.add_argument("scenario")
    sw.add_argument("--grid", action="append", metavar="KEY=V1,V2,...", help="an axis of the grid (repeat for more)")
    sw.add_argument("--cases", metavar="FILE.csv", help="cases as rows of a CSV whose header names the keys")
    sw.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a value in every case")
    sw.add_argument("--out", help="directory of the sweep (rerun with the same one to resume)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="a Dask distributed scheduler (tcp://host:8786)")
    sw.add_argument("--jobs", type=int, help="cases at a time on this machine (default: one per core)")
    sw.add_argument("--graph", action="store_true", help="each case through the node graph instead of one process")
    sw.set_defaults(func=cmd_sweep)
    se = sub.add_parser("sensitivity", help="how much each assumed parameter moves the results (Morris or Sobol "
                        "over the parameters' ranges), each case through the sweep machinery, resumable")
    se.add_argument("scenario")
    se.add_argument("--params", nargs="+", metavar="GLOB", help="shell patterns over the parameter names as --set "
                    "writes them, e.g. 'params.draft_gear.*' (default: every parameter with a range), and over the "
                    "scenario values with a plausible range (dynamics.notch_rate_per_s, train.initial_speed_kmh, "
                    "track.grade_permille, analysis.sn_exponent)")
    se.add_argument("--outputs", nargs="+", metavar="KEY", help="report values to analyse (default: "
                    "largest compression and tension with their couplers, latest brake and release start, mean "
                    "final cylinder, stop distance, lowest auxiliary reservoir; or a dotted report path)")
    se.add_argument("--method", default="morris", choices=METHODS)
    se.add_argument("--n", type=int, help="Morris: trajectories (default 10); Sobol: base samples, a power of 2 "
                    "(default 64)")
    se.add_argument("--jobs", type=int, help="cases at a time on this machine (default: one per core)")
    se.add_argument("--scheduler", metavar="ADDRESS", help="a Dask distributed scheduler (tcp://host:8786)")
    se.add_argument("--out", help="directory of the analysis (rerun with the same options to resume)")
    se.add_argument("--seed", type=int, default=1, help="seed of the design (default 1)")
    se.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a value in every case")
    se.set_defaults(func=cmd_sensitivity)
    op = sub.add_parser("optimize", help="the scenario values that minimize or maximize report values under "
                        "constraints (Optuna: TPE, NSGA-II for several objectives), each trial a case, resumable")
    op.add_argument("scenario")
    op.add_argument("--vary", action="append", metavar="KEY=LO:HI[:int|:log]", help="a value to choose: any "
                    "scenario key (commands.script[1].t_s, driver.settings.release_below_kmh, params.valve.service_d_m)"
                    " over LO..HI (:int an integer, :log evenly in its logarithm), or KEY=V1,V2,... one of the values")
    op.add_argument("--minimize", dest="objectives", action="append", type=lambda t: ("minimize", t),
                    metavar="OUTPUT", help="a report value to minimize (couplers.largest_compression.kn, "
                    "largest_tension_kn, stop.distance_m, time_to_30_kmh, ...) or arithmetic over them: max(largest_tension_kn, "
                    "largest_compression_kn); repeat for several (NSGA-II, a Pareto set)")
    op.add_argument("--maximize", dest="objectives", action="append", type=lambda t: ("maximize", t),
                    metavar="OUTPUT", help="a report value to maximize")
    op.add_argument("--constraint", action="append", metavar="'OUTPUT<=X'", help="a bound a trial must hold to "
                    "count: OUTPUT<=X, OUTPUT>=X or LO<=OUTPUT<=HI (e.g. 'lead.max_speed_kmh<=80')")
    op.add_argument("--trials", type=int, default=40, help="trials of the study (a rerun adds what is missing; "
                    "default 40)")
    op.add_argument("--jobs", type=int, help="cases at a time on this machine (default: one per core)")
    op.add_argument("--scheduler", metavar="ADDRESS", help="a Dask distributed scheduler (tcp://host:8786)")
    op.add_argument("--out", help="directory of the study (rerun with the same options to resume; several "
                    "processes with the same --out share the study)")
    op.add_argument("--seed", type=int, default=1, help="seed of the samplers (default 1)")
    op.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a value in every case")
    op.set_defaults(func=cmd_optimize)
    st = sub.add_parser("study", help="run a family of the study's cases and compare them")
    st.add_argument("family", choices=tuple(FAMILIES))
    st.add_argument("--inproc", action="store_true", help="each case in one process instead of the node graph")
    st.add_argument("--jobs", type=int, help="cases at a time (default: cores in one process, 1 graph per 4 cores)")
    st.add_argument("--out", help="directory for the family's bags, reports, table and plots")
    st.add_argument("--cases", help="comma-separated subset of the family (the first is the baseline)")
    st.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a value in every case")
    st.add_argument("--no-plots", action="store_true")
    st.add_argument("--over", action="append", metavar="KEY=V1,V2,...",
                    help="rerun the family for every combination of these values (conditions the study left open, "
                         "e.g. train.initial_speed_kmh=40,60,80) and tabulate which of the study's findings hold")
    st.set_defaults(func=cmd_study)
    return p


def _split_set(argv: list[str]) -> str:
    """A --set whose KEY and VALUE came as two arguments (``--set duration_s 5``): what to write instead."""
    for i, arg in enumerate(argv[:-2]):
        if arg == "--set" and "=" not in argv[i + 1] and not argv[i + 2].startswith("-"):
            return (f"--set {argv[i + 1]} {argv[i + 2]}: write KEY=VALUE as one argument: "
                    f"--set {argv[i + 1]}={argv[i + 2]}")
    return ""


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else [str(a) for a in argv]
    split = _split_set(argv)
    if split:
        return _error(argv[0] if argv and not argv[0].startswith("-") else "", split)
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
