"""Real multi-process ROS 2 graph runs: determinism, equality with the in-process run, isolation of
concurrent runs, driver commands from `heavyhaul brake`, and clean failure (killed node, hung node,
Ctrl-C, killed entry script) with no process left behind and a readable bag."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from conftest import HEAVYHAUL, ROOT, SCENARIOS, run_cli
from ros_heavyhaul.graph import domains
from ros_heavyhaul.analysis.report import report_bag

pytestmark = pytest.mark.graph
SMALL = SCENARIOS / "test_small.yaml"
ROUND_S = yaml.safe_load(SMALL.read_text())["schedule"]["exchange_step_ms"] * 1e-3


def physics(rep: dict) -> dict:
    """Everything in a report but the run section (wall time, mode)."""
    return {k: v for k, v in rep.items() if k != "run"}


def start(bag: Path, *sets: str, scenario: Path = SMALL, sigint=signal.SIG_DFL) -> subprocess.Popen:
    args = [*HEAVYHAUL, "run", str(scenario), "--bag", str(bag), "--quiet"]
    for s in sets:
        args += ["--set", s]
    # SIGINT as from a terminal by default, whatever this test inherits (a background job ignores it);
    # SIG_IGN starts the entry script as a non-interactive shell starts `heavyhaul run ... &`
    return subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, sigint))


def live_run_of(bag: Path, timeout_s: float = 60.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for r in domains.live_runs():
            if Path(r["bag"]) == bag:
                return r
        time.sleep(0.1)
    raise AssertionError(f"no live run for {bag}")


def pids_of(run_dir: str) -> list[int]:
    out = subprocess.run(["ps", "-eww", "-o", "pid,args"], capture_output=True, text=True).stdout
    return [int(line.split()[0]) for line in out.splitlines() if run_dir in line and "ps -eww" not in line]


def wait_rounds_started(run: dict, timeout_s: float = 60.0) -> None:
    """Until the coordinator reports progress (its log shows the graph running)."""
    marker = Path(run["run_dir"]) / "brake_1.log"
    deadline = time.monotonic() + timeout_s
    bag_files = lambda: list(Path(run["bag"]).glob("*.mcap"))  # noqa: E731
    while time.monotonic() < deadline:
        if marker.parent.exists() and bag_files() and bag_files()[0].stat().st_size > 200_000:
            return
        time.sleep(0.1)
    raise AssertionError("the graph did not start its rounds")


def meta(bag: Path) -> dict:
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return json.loads(info["custom_data"]["heavyhaul.run"])


def assert_no_processes(run_dir: str, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while pids_of(run_dir) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not pids_of(run_dir), f"processes left behind: {pids_of(run_dir)}"


def test_graph_is_deterministic_equals_inproc_and_concurrent_runs_are_isolated(tmp_path):
    # two graph runs at the same time: each locks its own ROS domain, so they cannot cross-talk
    a, b = start(tmp_path / "a"), start(tmp_path / "b")
    domains_seen = {live_run_of(tmp_path / "a")["domain_id"], live_run_of(tmp_path / "b")["domain_id"]}
    out_a, out_b = a.communicate(timeout=300), b.communicate(timeout=300)
    assert a.returncode == 0, out_a[1]
    assert b.returncode == 0, out_b[1]
    assert len(domains_seen) == 2
    run_cli("run", SMALL, "--inproc", "--bag", tmp_path / "c", "--quiet", check=True)
    ra, rb, rc = (report_bag(tmp_path / n) for n in "abc")
    assert ra["run"]["mode"] == "graph" and rc["run"]["mode"] == "inproc"
    assert ra["run"]["nodes"] == 9
    # identical numbers, not close ones: the lockstep schedule is the same in both
    assert physics(ra) == physics(rb) == physics(rc)
    assert "lockstep:" in out_a[0] and "ms per round" in out_a[0]


def test_brake_command_reaches_a_waiting_run(tmp_path):
    bag = tmp_path / "w"
    proc = start(bag, "commands.wait_for_user=true", "commands.script=[]", "duration_s=4")
    run = live_run_of(bag)
    sent = run_cli("brake", "service", "--reduction-kpa", "70", "--domain", run["domain_id"], timeout=120)
    assert sent.returncode == 0, sent.stderr
    out = proc.communicate(timeout=300)
    assert proc.returncode == 0, out[1]
    rep = report_bag(bag)
    assert rep["brake"]["application_command_s"] == 0.0
    assert max(v for v in rep["brake"]["wagon_bc_max_kpa"]) > 10.0


def _failing_run(tmp_path, action, *sets, sigint=signal.SIG_DFL):
    bag = tmp_path / "f"
    proc = start(bag, "duration_s=60", "graph.node_timeout_s=3", *sets, sigint=sigint)
    try:
        run = live_run_of(bag)
        wait_rounds_started(run)
        action(proc, run)
        out = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:        # a failing test must not leave a run behind
            proc.send_signal(signal.SIGINT)
            proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert_no_processes(run["run_dir"])
    m = meta(bag)                                  # the bag is closed and readable
    assert m["status"] == "failed" and 0 < m["completed_rounds"] < m["rounds"]
    rep = report_bag(bag)
    assert rep["sim_time_s"] == pytest.approx(m["completed_rounds"] * ROUND_S)
    assert len(rep["couplers"]["max_tension_kn"]) == 25
    return out, m


def _pid_of(run, name):
    for pid in pids_of(run["run_dir"]):
        args = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        if any(name.encode() in a for a in args):
            return pid
    raise AssertionError(f"no process for {name}")


@pytest.mark.parametrize("sigint", [signal.SIG_DFL, signal.SIG_IGN], ids=["terminal", "background"])
def test_killed_node_fails_the_run_naming_it(tmp_path, sigint):
    """Also when the entry script was started in the background (SIGINT ignored, and inherited so by its
    children unless the launcher resets it: the coordinator then missed the launcher's "end the run" and the
    run ended on its own 3 s timeout, naming the wrong cause)."""
    def kill(proc, run):
        import os
        os.kill(_pid_of(run, "brake_submodel_node"), signal.SIGKILL)
    out, m = _failing_run(tmp_path, kill, sigint=sigint)
    assert "brake_" in m["error"] and "signal 9" in m["error"]
    assert "brake_" in out[1]


def test_hung_node_times_out_naming_it(tmp_path):
    def hang(proc, run):
        import os
        os.kill(_pid_of(run, "dynamics_node"), signal.SIGSTOP)
    out, m = _failing_run(tmp_path, hang)
    assert "node dynamics did not answer" in m["error"]


def test_ctrl_c_ends_the_run_cleanly(tmp_path):
    out, m = _failing_run(tmp_path, lambda proc, run: proc.send_signal(signal.SIGINT))
    assert "interrupted" in m["error"]


def test_killed_entry_script_leaves_no_node_behind(tmp_path):
    out, m = _failing_run(tmp_path, lambda proc, run: proc.send_signal(signal.SIGKILL))


def test_killed_recorder_leaves_a_recovered_bag(tmp_path):
    def kill(proc, run):
        import os
        os.kill(_pid_of(run, "recorder_node"), signal.SIGKILL)
    out, m = _failing_run(tmp_path, kill)
    assert "recorder" in m["error"] and "recovered" in m["error"]
    assert list((tmp_path / "f").glob("*.mcap.partial"))


def test_commands_from_a_bag_replays_a_live_drive_exactly(tmp_path):
    """A run driven live by two `heavyhaul brake` commands (the second at whatever time it lands), then a new run
    with --commands-from that bag: the same bag contents, message for message, byte for byte (all but the user's
    /driver_command, which the replay does not have, and the lockstep's wall-clock profile /lockstep/done)."""
    from rosbags.rosbag2 import Reader
    live = tmp_path / "live"
    # 60 s of simulation: the second command lands within the run even on a loaded machine
    proc = start(live, "commands.wait_for_user=true", "commands.script=[]", "duration_s=60")
    run = live_run_of(live)
    assert run_cli("brake", "service", "--reduction-kpa", "60", "--electric-brake", "0.5",
                   "--domain", run["domain_id"], timeout=120).returncode == 0
    assert run_cli("brake", "release", "--traction", "0.3", "--domain", run["domain_id"], timeout=120).returncode == 0
    out = proc.communicate(timeout=300)
    assert proc.returncode == 0, out[1]
    replay = tmp_path / "replay"
    run_cli("run", SMALL, "--commands-from", live, "--bag", replay, "--quiet", "--set", "duration_s=60", check=True)

    def contents(bag):
        with Reader(bag) as r:
            conns = [c for c in r.connections if c.topic not in ("/driver_command", "/lockstep/done")]
            # messages of different topics with one stamp arrive at the recorder in any order: sort by topic
            return sorted((c.topic, t, bytes(raw)) for c, t, raw in r.messages(connections=conns))
    a, b = contents(live), contents(replay)
    commands = [m for m in a if m[0] == "/lockstep/command"]
    # the service started the waiting run at 0 s; the release took effect at whatever round it landed
    assert len(commands) == 2 and commands[0][1] == 0 and commands[1][1] > 0
    assert len(a) == len(b) and a == b
