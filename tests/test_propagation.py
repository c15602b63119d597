"""Brake (application) and release propagation speeds along the pipe: measured, and physical."""

import math

import numpy as np
import pytest

from conftest import SCENARIOS
from ros_heavyhaul.commands import Command
from ros_heavyhaul.model import build_model
from ros_heavyhaul.parameters import AMBIENT_K, GAMMA_AIR, R_AIR_J_KGK
from ros_heavyhaul.scenario import load_scenario
from ros_heavyhaul.schedule import InprocGraph


@pytest.fixture(scope="module")
def run():
    model = build_model(load_scenario(SCENARIOS / "propagation_108.yaml"))
    g = InprocGraph(model)
    for k in range(model.timing.n_rounds):
        g.round(k, model.script.at(k * model.timing.dt_ns, Command()))
    out = g.states.brakes[1]
    centres = np.array([model.layout.dx_m[: model.layout.tee_cell[v]].sum() for v in model.consist.wagon_vehicles])
    return centres, out


def wave_speed(x_m, t_ns):
    ok = t_ns >= 0
    slope = np.polyfit(t_ns[ok] * 1e-9, x_m[ok], 1)[0]        # m/s, least squares over the wagons
    return slope, ok.sum()


def test_application_wave_is_physical(run):
    x, out = run
    speed, n = wave_speed(x[10:], out.brake_start_ns[10:])
    sound = math.sqrt(GAMMA_AIR * R_AIR_J_KGK * AMBIENT_K)
    print(f"application wave: {speed:.0f} m/s over {n} wagons (speed of sound {sound:.0f} m/s)")
    assert n == 98                                            # every wagon behind the tenth applied
    assert 0.0 < speed < sound


def test_release_wave_is_physical(run):
    x, out = run
    speed, n = wave_speed(x[10:], out.release_start_ns[10:])
    sound = math.sqrt(GAMMA_AIR * R_AIR_J_KGK * AMBIENT_K)
    print(f"release wave: {speed:.0f} m/s over {n} wagons")
    assert n == 98
    assert 0.0 < speed < sound
