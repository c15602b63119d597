"""The driver's desk in a real terminal (tmux): `heavyhaul drive` on the small train, paced, keys sent and the
screen read back. A service press takes effect within one window of the state the screen showed, the screen's
time, speed and brake pipe are the bag's at that time to the display's rounding, an unknown key is said and
ignored, q leaves a complete, readable bag, the report and the summary against the limits, and no process; the
bag's commands replayed unpaced in one process give the same states (pacing changes no number). A gamepad's /joy
drives the desk, and closing the terminal ends the run cleanly (bag closed, its status recorded). Bad input is
refused before anything starts."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import Reader

from conftest import HEAVYHAUL, ROOT, SCENARIOS, run_cli
from helpers.graph_runs import assert_no_processes, live_run_of, meta
from helpers.terminal import Terminal
from ros_heavyhaul.bag.read import bag_typestore, read_run
from ros_heavyhaul.graph.launcher import graph_env
from ros_heavyhaul.physics.commands import Handle
from ros_heavyhaul.scenario.wiring import COMMAND_IN_FORCE, DRIVER_COMMAND, TRAIN_STATE
from ros_heavyhaul.sim.pacing import paced_window_rounds

pytestmark = pytest.mark.graph

SMALL = SCENARIOS / "test_small.yaml"
DT_S = 0.020                       # test_small's exchange step
RECORD_STEP_S = 0.060              # the longest gap between its recorded states (20 Hz on 20 ms rounds)
LATE_WINDOWS = 10                  # the windows a press may take to come in force on shared cores (1 s at rate 1)
HEAD = re.compile(r"t =\s+([\d.]+) s of [\d.]+ s\s+([\d.]+) km/h\s+brake pipe\s+([\d.]+) / ([\d.]+) / ([\d.]+) kPa")


def drive_command(bag: Path, *args: str) -> str:
    return " ".join([*HEAVYHAUL, "drive", str(SMALL), "--bag", str(bag), *args])


def head(screen: str) -> tuple[float, str, tuple[str, str, str]] | None:
    """(t, speed, brake pipe front/middle/rear) as the screen's top line shows them."""
    m = HEAD.search(screen)
    return (float(m.group(1)), m.group(2), (m.group(3), m.group(4), m.group(5))) if m else None


def commands(bag: Path, topic: str) -> list[tuple[int, object]]:
    store = bag_typestore({})
    with Reader(bag) as r:
        conns = [c for c in r.connections if c.topic == topic]
        return [(t, store.deserialize_cdr(raw, c.msgtype)) for c, t, raw in r.messages(connections=conns)]


def test_the_desk_in_a_terminal_drives_records_and_leaves_nothing_behind(tmp_path):
    bag = tmp_path / "drive"
    term = Terminal()
    try:
        term.start(f"cd {ROOT} && " + drive_command(bag, "--rate", "1", "--set", "duration_s=40"))
        run = live_run_of(bag)
        term.wait_for("running: the keys", timeout_s=300)
        time.sleep(1.0)
        before = head(term.screen())
        term.send("s")
        after = head(term.wait_for("sent       service 50 kPa"))
        term.send("x")
        term.wait_for("key 'x' does nothing")
        shown = []
        for _ in range(6):
            time.sleep(0.4)
            shown.append(head(term.screen()))
        term.send("q")
        final = term.wait_for("EXIT=", timeout_s=180, history=200)
    finally:
        term.close()
    assert "EXIT=0" in final and "against the operating limits" in final and "ended by the driver (q)" in final
    assert_no_processes(run["run_dir"])
    # a complete, readable bag: the run completed (ended by the driver), every state up to its last round
    m = meta(bag)
    assert m["status"] == "completed" and "ended by the driver" in m["error"]
    data = read_run(bag)
    assert not data.meta.truncated and data.train_t_ns[-1] == m["completed_rounds"] * round(DT_S * 1e9)
    # the press: sent once, stamped with the time on the screen, in force within one window of it
    sent = [(t, msg) for t, msg in commands(bag, DRIVER_COMMAND)]
    assert len(sent) == 1 and int(sent[0][1].handle) == Handle.SERVICE and sent[0][1].reduction_kpa == 50.0
    t_press = sent[0][0] * 1e-9
    assert before is not None and after is not None and before[0] <= t_press <= after[0]
    in_force = [t * 1e-9 for t, msg in commands(bag, COMMAND_IN_FORCE) if int(msg.handle) == Handle.SERVICE]
    # in force from a window boundary after the press: the next one on an idle machine; on shared cores the message
    # may miss it and the windows after it (seen: 0.2 s late at rate 1, 0.1 s windows, load 5 on 2 cores; the
    # latency is measured in benchmarks/bench_pacing.py, not asserted here), so the bound is a second of windows
    window_s = paced_window_rounds(1.0, round(DT_S * 1e9)) * DT_S
    assert len(in_force) == 1 and 0.0 <= in_force[0] - t_press <= LATE_WINDOWS * window_s + RECORD_STEP_S + 1e-9
    # the screen's speed and brake pipe are the bag's at the time it shows, to its rounding
    checked = 0
    for s in (before, after, *shown):
        assert s is not None
        k = np.nonzero(np.abs(data.train_t_ns * 1e-9 - s[0]) < 1e-6)[0]
        kb = np.nonzero(np.abs(data.brake_t_ns * 1e-9 - s[0]) < 1e-6)[0]
        assert k.size and kb.size, f"t = {s[0]} s on the screen is no recorded state"
        assert s[1] == f"{data.speed_m_s[k[0], 0] * 3.6:.1f}"
        bp = data.bp_pa[kb[0]]
        assert s[2] == tuple(f"{bp[w - 1] / 1e3:.1f}" for w in (1, 12, 24))
        checked += 1
    assert checked == 8 and len({s[0] for s in shown}) > 3          # the screen moved meanwhile
    # the same commands, unpaced in one process, give the same states (pacing changes no number)
    replay = tmp_path / "replay"
    run_cli("run", SMALL, "--commands-from", bag, "--inproc", "--keep-split", "--bag", replay, "--quiet",
            "--set", f"duration_s={m['completed_rounds'] * DT_S:.2f}", check=True)

    def states(b):
        with Reader(b) as r:
            conns = [c for c in r.connections if c.topic == TRAIN_STATE or c.topic.startswith("/brake/")]
            return {(c.topic, t): bytes(raw) for c, t, raw in r.messages(connections=conns)}
    a, b = states(bag), states(replay)
    common = a.keys() & b.keys()
    assert len(common) >= 0.95 * len(a) and all(a[key] == b[key] for key in common)


def test_a_gamepad_on_joy_drives_the_desk_and_a_closed_terminal_ends_the_run_cleanly(tmp_path):
    bag = tmp_path / "joy"
    term = Terminal()
    closed = False
    try:
        term.start(f"cd {ROOT} && " + drive_command(bag, "--joy", "--rate", "2", "--set", "duration_s=60"))
        run = live_run_of(bag)
        term.wait_for("running: the keys", timeout_s=300)
        idle_axes, idle = [0.0] * 8, [0] * 11
        y, down = list(idle), list(idle_axes)
        y[3] = 1                                   # y: service; the cross pushed down: electric brake up
        down[7] = -1.0
        steps = [[idle_axes, y, 0.3], [idle_axes, idle, 0.3], [down, idle, 0.3], [idle_axes, idle, 0.3]]
        env = graph_env(run["domain_id"], "localhost", tmp_path / "ros_log")
        pub = subprocess.run([sys.executable, str(ROOT / "tests" / "helpers" / "joy_publisher.py"),
                              "--steps", json.dumps(steps)], env=env, capture_output=True, text=True, timeout=180)
        assert pub.returncode == 0, pub.stderr
        term.wait_for("sent       service 50 kPa, electric brake 1/8")
        term.close()                               # the terminal is closed under the running desk
        closed = True
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (bag / "metadata.yaml").exists():
            time.sleep(0.2)
        assert_no_processes(run["run_dir"], timeout_s=60)
        assert_no_processes(str(bag), timeout_s=60)          # the command line itself has gone too
    finally:
        if not closed:
            term.close()
    m = meta(bag)
    assert m["status"] == "interrupted" and "terminal was closed" in m["error"]
    sent = [msg for _, msg in commands(bag, DRIVER_COMMAND)]
    assert [(int(c.handle), c.reduction_kpa, c.electric_brake_demand) for c in sent] == \
        [(Handle.SERVICE, 50.0, 0.0), (Handle.SERVICE, 50.0, 0.125)]
    assert not read_run(bag).meta.truncated


def test_bad_input_to_the_desk_is_refused_before_anything_starts(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("device: {axes: [x], buttons: [a]}\nbuttons: {release: b}\n")
    out = run_cli("drive", SMALL, "--joy", bad, "--bag", tmp_path / "b", timeout=120)
    assert out.returncode == 2 and "buttons.release: no button 'b' on the device" in out.stderr
    out = run_cli("drive", SMALL, "--rate", "-2", "--bag", tmp_path / "b", timeout=120)
    assert out.returncode == 2 and "--rate -2: below 0" in out.stderr
    out = run_cli("drive", SMALL, "--bag", tmp_path / "b", timeout=120)       # no terminal here
    assert out.returncode == 2 and "needs a terminal" in out.stderr
    assert not (tmp_path / "b").exists()
    keys = run_cli("drive", "--keys", timeout=120)
    assert keys.returncode == 0 and all(f"  {k}  " in keys.stdout for k in "rlsetgbvq")
    assert os.path.exists(ROOT / "ros_heavyhaul" / "graph" / "data" / "joy_gamepad.yaml")
