"""The control valve's chamber flows (physics/stability.py, kern_valve.implicit_flow): an explicit step chatters
beyond the pair's explicit limit, the kernels' flow update does not at any step and is exact for a linear pair;
the load check refuses a step beyond the valves' shown accuracy and names the keys."""

import math

import pytest

from conftest import SCENARIOS
from ros_heavyhaul.physics.kern_gas import orifice
from ros_heavyhaul.physics.kern_valve import implicit_flow
from ros_heavyhaul.physics.constants import GAMMA_AIR, R_AIR_J_KGK
from ros_heavyhaul.physics.parameters import AmbientParams, ControlValveParams, OrificeParams, area_of
from ros_heavyhaul.physics.stability import TOLERANCE_PA, explicit_limits, step_limit_s
from ros_heavyhaul.scenario.model import build_model
from ros_heavyhaul.scenario.schema import load_scenario
AMBIENT_K, ATMOSPHERE_ABS_PA = AmbientParams().temperature_k, AmbientParams().pressure_abs_pa   # the defaults


def blowdown(dt_s: float, volume_m3: float, cd_area_m2: float, op: OrificeParams, implicit: bool) -> list[float]:
    """|p - p_atm| after every step of 1 s of a chamber blowing down from 300 kPa gauge to the atmosphere
    (adiabatic, as the limit assumes), the flow explicit or as the kernels take it."""
    p, atm, t = ATMOSPHERE_ABS_PA + 300e3, ATMOSPHERE_ABS_PA, AMBIENT_K
    out = []
    for _ in range(int(1.0 / dt_s)):
        q = orifice(p, t, atm, t, cd_area_m2, op.linear_pressure_ratio)
        if implicit:
            q = implicit_flow(q, p - atm, t, 1.0 / volume_m3, 0.0, dt_s)
        p -= dt_s * GAMMA_AIR * R_AIR_J_KGK * t / volume_m3 * q
        out.append(abs(p - atm))
    return out


def z3_exhaust() -> tuple[float, float, float, OrificeParams]:
    vp, op = ControlValveParams(), OrificeParams()
    volume, cda = vp.z3_chamber_m3, op.discharge_coefficient * area_of(vp.bc_exhaust_d_m)
    return volume, cda, step_limit_s(cda, (volume,), ATMOSPHERE_ABS_PA + TOLERANCE_PA, TOLERANCE_PA, op), op


def test_an_explicit_step_chatters_beyond_the_limit_as_the_stability_module_says():
    volume, cda, limit, op = z3_exhaust()
    late = lambda dt: max(blowdown(dt, volume, cda, op, implicit=False)[int(0.5 / dt):])  # noqa: E731
    assert late(0.9 * limit) < TOLERANCE_PA                   # below: within the tolerance ...
    assert late(0.5 * limit) < 0.3 * TOLERANCE_PA             # ... shrinking as dt^2 (0.25 tol)
    assert late(1.2 * limit) > TOLERANCE_PA                   # above: beyond it
    assert late(2.0 * limit) == pytest.approx(4.0 * TOLERANCE_PA, rel=0.1)   # the sqrt law: dt^2


@pytest.mark.parametrize("factor", [1.0, 5.0, 25.0])
def test_the_kernels_flow_never_overshoots_at_any_step(factor):
    volume, cda, limit, op = z3_exhaust()
    dp = blowdown(factor * limit, volume, cda, op, implicit=True)
    assert all(b <= a for a, b in zip([300e3] + dp, dp))        # monotone decay: never past balance
    assert dp[-1] < 0.01 * TOLERANCE_PA                        # and it reaches it


def test_the_kernels_flow_is_the_exact_decay_of_a_linear_pair():
    """Two chambers in the orifice's linear range (dp small): the pressure difference after any step is the
    exact exponential; the explicit step of the same size is not."""
    op, t = OrificeParams(), AMBIENT_K
    va, vb, cda = 2e-3, 5e-3, 1e-6
    pa0, pb0 = ATMOSPHERE_ABS_PA + 500e3, ATMOSPHERE_ABS_PA + 499.5e3
    k = orifice(pa0, t, pb0, t, cda, op.linear_pressure_ratio) / (pa0 - pb0)
    lam = GAMMA_AIR * R_AIR_J_KGK * t * k * (1 / va + 1 / vb)
    for dt in (0.1 / lam, 1.0 / lam, 10.0 / lam):
        q = implicit_flow(k * (pa0 - pb0), pa0 - pb0, t, 1 / va, 1 / vb, dt)
        pa = pa0 - dt * GAMMA_AIR * R_AIR_J_KGK * t / va * q
        pb = pb0 + dt * GAMMA_AIR * R_AIR_J_KGK * t / vb * q
        assert (pa - pb) / (pa0 - pb0) == pytest.approx(math.exp(-lam * dt), rel=1e-9, abs=1e-12)


def test_the_stiffest_pairs_are_the_exhaust_path():
    limits = explicit_limits(ControlValveParams(), OrificeParams(), ATMOSPHERE_ABS_PA + 600e3)
    assert len(limits) == 11
    assert "bc_release_port_d_m" in limits[0][1] and "bc_exhaust_d_m" in limits[1][1]
    assert 1e-3 < limits[0][0] < 4e-3                           # below the default 4 ms step: why flows are implicit


def test_load_refuses_a_brake_step_beyond_the_valves_shown_accuracy():
    sets = ["schedule.brake_substep_ms=10", "brake.cell_m=5"]           # within the pipe's acoustic limit
    with pytest.raises(ValueError) as err:
        build_model(load_scenario(SCENARIOS / "test_small.yaml", sets))
    msg = str(err.value)
    assert "schedule.brake_substep_ms = 10 ms" in msg and "valve.max_brake_step_s" in msg
    assert "test_small.yaml" in msg
    build_model(load_scenario(SCENARIOS / "test_small.yaml", sets + ["schedule.check_stability=false"]))
    build_model(load_scenario(SCENARIOS / "test_small.yaml", ["schedule.brake_substep_ms=5", "brake.cell_m=2"]))
