"""The report's ``speeds`` section: the time and distance the lead takes to reach a speed, against closed forms,
and as an output of sensitivity and optimize (``time_to_N_kmh``)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENARIOS, run_cli
from ros_heavyhaul.analysis import objectives, speeds
from ros_heavyhaul.analysis.report import report_bag
from ros_heavyhaul.analysis.sensitivity import output_path
from ros_heavyhaul.bag.read import RunData
from ros_heavyhaul.bag.runmeta import RunMeta
from ros_heavyhaul.errors import NoValueError, OptimizeError, SensitivityError
from ros_heavyhaul.physics.commands import Handle

S = 1_000_000_000
SMALL = SCENARIOS / "test_small.yaml"


def uniform(v0_m_s: float, a_m_s2: float, t_app_s: float, t_end_s: float, dt_s: float) -> RunData:
    """A lead at v0 until the application command at t_app, then at constant acceleration a (down to rest)."""
    t = np.arange(0.0, t_end_s + dt_s / 2, dt_s)
    tau = np.clip(t - t_app_s, 0.0, None)
    if a_m_s2 < 0:
        tau = np.minimum(tau, -v0_m_s / a_m_s2)        # at rest after v0/|a|
    v = v0_m_s + a_m_s2 * tau
    x = v0_m_s * np.minimum(t, t_app_s) + v0_m_s * tau + 0.5 * a_m_s2 * tau ** 2
    return RunData(meta=RunMeta(), train_t_ns=np.round(t * S).astype(np.int64), speed_m_s=v[:, None],
                   position_m=x[:, None], commands=[(int(t_app_s * S), int(Handle.SERVICE), 50.0)],
                   command_demands=[(0.0, 0.0)])


def test_a_uniform_braking_against_its_closed_form():
    """From 72 km/h at 0.5 m/s^2 after the command at 5 s (samples every 0.1 s):
    N km/h is reached (20 - N/3.6)/0.5 s after it, (20^2 - (N/3.6)^2)/(2*0.5) m on (linear between samples:
    exact in time, within a*dt^2/8 = 0.6 mm in distance); every whole km/h from 72 down to 0 is listed."""
    data = uniform(20.0, -0.5, 5.0, 60.0, 0.1)
    sec = speeds.speeds_section(data, data.commands[0][0])
    assert sec["from_s"] == pytest.approx(5.0, abs=1e-9) and sec["initial_kmh"] == pytest.approx(72.0, abs=1e-9)
    assert sorted(int(k[4:]) for k in sec if k.startswith("kmh_")) == list(range(0, 73))
    for n in (0, 1, 30, 36, 71):
        u = (n or speeds.STOPPED_KMH) / 3.6          # 0 km/h: below the stop's 0.1 km/h
        got = sec[f"kmh_{n}"]
        assert got["after_s"] == pytest.approx((20.0 - u) / 0.5, abs=1e-9)
        assert got["t_s"] == pytest.approx(5.0 + (20.0 - u) / 0.5, abs=1e-9)
        assert got["distance_m"] == pytest.approx((400.0 - u * u) / 1.0, abs=1e-3)
    assert sec["kmh_72"]["after_s"] == 0.0          # the speed at the origin is reached at once


def test_a_rising_speed_and_one_never_reached():
    """From 36 km/h at +0.2 m/s^2 for 50 s (to 72 km/h): 54 km/h after (15 - 10)/0.2 = 25 s; nothing above 72 km/h
    nor below 36 km/h is listed, and as an output a speed never reached has no value, naming it."""
    data = uniform(10.0, 0.2, 0.0, 50.0, 0.5)
    sec = speeds.speeds_section(data, None)
    assert sec["from_s"] == 0.0
    assert sorted(int(k[4:]) for k in sec if k.startswith("kmh_")) == list(range(36, 73))
    assert sec["kmh_54"]["after_s"] == pytest.approx(25.0, abs=1e-9)
    assert sec["kmh_54"]["distance_m"] == pytest.approx(10 * 25 + 0.1 * 25 ** 2, abs=0.01)
    report = {"speeds": sec}
    assert objectives.parse_expression("time_to_54_kmh", "--minimize").value(report) == pytest.approx(25.0)
    assert objectives.parse_expression("distance_to_54_kmh / 1000", "--minimize").value(report) == pytest.approx(
        0.3125, abs=1e-5)
    with pytest.raises(NoValueError, match="speeds.kmh_80.after_s has no value"):
        objectives.parse_expression("time_to_80_kmh", "--minimize").value(report)


def test_speed_outputs_are_named_and_checked():
    assert output_path("time_to_30_kmh") == "speeds.kmh_30.after_s"
    assert output_path("distance_to_0_kmh") == "speeds.kmh_0.distance_m"
    assert output_path("speeds.kmh_30.t_s") == "speeds.kmh_30.t_s"
    for bad in ("speeds.kmh_030.t_s", "speeds.kmh_30.speed", "time_to_30.5_kmh", "speeds.kmh_1000.t_s"):
        with pytest.raises(SensitivityError, match="not a report value"):
            output_path(bad)
    with pytest.raises(OptimizeError, match="not a report value"):
        objectives.parse_expression("time_to_3x_kmh", "--minimize")


def test_a_run_reports_the_speeds_it_reached_as_its_stop(tmp_path):
    """The small train's emergency stop from 20 km/h: its time and distance to 0 km/h are the stop's, and the times
    to 19 .. 1 km/h rise as the speed falls."""
    bag = tmp_path / "b"
    res = run_cli("run", SMALL, "--inproc", "--quiet", "--bag", bag, "--set", "duration_s=30",
                  "--set", "train.initial_speed_kmh=20", "--set", "commands.script[0].handle=emergency",
                  "--set", "commands.script[1].handle=emergency", timeout=300)
    assert res.returncode == 0, res.stderr
    rep = report_bag(bag).to_dict()
    st, sp = rep["stop"], rep["speeds"]
    assert st["stopped"] and sp["from_s"] == st["from_s"]
    assert sp["kmh_0"]["after_s"] == pytest.approx(st["time_s"], abs=1e-9)
    assert sp["kmh_0"]["distance_m"] == pytest.approx(st["distance_m"], abs=1e-6)
    after = [sp[f"kmh_{n}"]["after_s"] for n in range(19, -1, -1)]
    assert all(a < b for a, b in zip(after, after[1:])) and after[0] > 0.0
    assert not any(k.startswith("kmh_") and int(k[4:]) > 20 for k in sp)
