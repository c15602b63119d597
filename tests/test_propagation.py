"""Brake (application) and release propagation speeds along the pipe: measured, and physical."""

import math
from dataclasses import replace

import numpy as np
import pytest

from conftest import SCENARIOS
from ros_heavyhaul.commands import Command
from ros_heavyhaul.model import build_model
from ros_heavyhaul.parameters import AMBIENT_K, GAMMA_AIR, R_AIR_J_KGK
from ros_heavyhaul.scenario import load_scenario
from ros_heavyhaul.schedule import InprocGraph


def propagate(**valve):
    model = build_model(load_scenario(SCENARIOS / "propagation_108.yaml"))
    if valve:
        bp = model.brake_params
        model.brake_params = replace(bp, valve=replace(bp.valve, **valve))
    g = InprocGraph(model)
    for k in range(model.timing.n_rounds):
        g.round(k, model.script.at(k * model.timing.dt_ns, Command()))
    out = g.states.brakes[1]
    centres = np.array([model.layout.dx_m[: model.layout.tee_cell[v]].sum() for v in model.consist.wagon_vehicles])
    return centres, out


@pytest.fixture(scope="module")
def run():
    return propagate()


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


def test_accelerated_release_speeds_the_release_wave(run):
    """The accelerated-release reservoirs (11 L each, let into the pipe while the cylinder's exhaust holds
    the Z3 chamber open) carry the release along the block: without them (a closed check valve) the wave
    is the pipe's charge from the locomotive alone and much slower."""
    x, out = run
    with_arr, _ = wave_speed(x[10:], out.release_start_ns[10:])
    x0, out0 = propagate(accel_release_d_m=1e-6)
    without, n = wave_speed(x0[10:], out0.release_start_ns[10:])
    print(f"release wave with accelerated release {with_arr:.0f} m/s, without {without:.0f} m/s")
    assert n == 98
    assert with_arr > 1.5 * without
    assert out.release_start_ns.max() < out0.release_start_ns.max()
