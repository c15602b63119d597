"""The brake cylinder's piston: its travel to the shoes' contact against the release spring, past it against the
rigging's elasticity too, so that the cylinder's volume follows its pressure; within its friction band, so that the
travel lags the pressure both ways (kern_valve.bc_travel, physics/parameters.py ControlValveParams)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENARIOS
from ros_heavyhaul.physics import kern_valve
from ros_heavyhaul.physics.commands import Command
from ros_heavyhaul.physics.parameters import AmbientParams, ControlValveParams, OrificeParams
from ros_heavyhaul.sim.assemble import build_model
from ros_heavyhaul.scenario.schema import load_scenario
from ros_heavyhaul.sim.schedule import InprocGraph

VP = ControlValveParams()


def _record(**changes):
    import dataclasses
    return kern_valve.pack(dataclasses.replace(VP, **changes), OrificeParams(), AmbientParams())[0]


def test_the_travel_is_the_spring_alone_to_the_contact_and_both_stiffnesses_past_it():
    v = _record()
    k_s, s_c, k_r = VP.bc_release_spring_n_m, VP.bc_stroke_m, 1.0 / VP.bc_rigging_compliance_m_per_n
    assert kern_valve.bc_travel(300.0, v) == pytest.approx(300.0 / k_s)                 # short of the shoes
    assert kern_valve.bc_travel(k_s * s_c, v) == pytest.approx(s_c)                    # at their contact
    f = 20e3                                                                            # a full service's rod force
    assert kern_valve.bc_travel(f, v) == pytest.approx(s_c + (f - k_s * s_c) / (k_s + k_r))
    assert 0.010 < kern_valve.bc_travel(f, v) - s_c < 0.018                             # 13 mm past the contact
    rigid = _record(bc_rigging_compliance_m_per_n=0.0)
    assert kern_valve.bc_travel(f, rigid) == s_c                                       # rigid: stops there


def _stand(*script: str, until_s: float, compliance: float | None = None):
    """The charged single wagon on the stand: (t, cylinder [Pa gauge], reservoir, piston travel [m]) each round."""
    sets = ["brake.charged=true", f"duration_s={until_s}", f"commands.script=[{', '.join(script)}]"]
    if compliance is not None:
        sets.append(f"params.valve.bc_rigging_compliance_m_per_n={compliance}")
    model = build_model(load_scenario(SCENARIOS / "stand_single_wagon.yaml", sets))
    g = InprocGraph(model, threads=1)
    t, bc, ar, stroke = [], [], [], []
    try:
        for k in range(model.timing.n_rounds):
            st = g.round(k, model.script.at(k * model.timing.dt_ns, Command()))
            t.append((k + 1) * model.timing.dt_ns * 1e-9)
            bc.append(st.brakes[1].brake_cylinder_pa[0])
            ar.append(st.brakes[1].aux_reservoir_pa[0])
            stroke.append(g.brakes[1].sub.valves.bc_stroke_m[0])
    finally:
        g.close()
    return np.array(t), np.array(bc), np.array(ar), np.array(stroke)


FULL = "{t_s: 1.0, handle: service, reduction_kpa: 170.0}"


@pytest.fixture(scope="module")
def full_service():
    return {"elastic": _stand(FULL, "{t_s: 60.0, handle: release}", until_s=100.0),
            "rigid": _stand(FULL, until_s=60.0, compliance=0.0)}


def test_at_a_full_service_the_piston_travels_past_the_contact_as_the_closed_form_says(full_service):
    t, bc, ar, stroke = full_service["elastic"]
    held = (t > 50.0) & (t < 60.0)
    assert np.abs(ar[held] - bc[held]).max() < 3e3                     # reservoir and cylinder equalized
    f = bc[held].mean() * VP.bc_area_m2 - VP.bc_release_spring_preload_n
    band = [kern_valve.bc_travel(f + d, _record()) for d in (-VP.bc_piston_friction_n, VP.bc_piston_friction_n)]
    assert band[0] - 1e-4 <= stroke[held].mean() <= band[1] + 1e-4    # inside its friction band at that pressure
    assert stroke[held].mean() - VP.bc_stroke_m > 0.010                # past the shoes' contact by > 10 mm


def test_the_larger_volume_lowers_the_equalization_as_the_gas_law_says(full_service):
    """Same air in reservoir and cylinder, isothermal at the end (the chambers relax to the wall in 20 s): the
    rigid rigging's equalization times its volume over the elastic one's volume."""
    atm = AmbientParams().pressure_abs_pa
    fixed = VP.bc_dead_volume_m3 + VP.bc_branch_volume_m3
    ends = {}
    for name, (t, bc, _ar, stroke) in full_service.items():
        held = (t > 50.0) & (t < 60.0)
        ends[name] = (bc[held].mean() + atm, fixed + VP.bc_area_m2 * stroke[held].mean())
    (p_r, v_r), (p_e, v_e) = ends["rigid"], ends["elastic"]
    assert v_r == pytest.approx(fixed + VP.bc_area_m2 * VP.bc_stroke_m)
    expected = p_r * (VP.aux_reservoir_m3 + v_r) / (VP.aux_reservoir_m3 + v_e)
    assert p_r - p_e > 5e3                                              # the elastic rigging equalizes lower ...
    assert p_e == pytest.approx(expected, abs=0.15 * (p_r - p_e))      # ... by what the volumes say, within 15 %


def test_the_travel_lags_the_pressure_both_ways_and_the_release_completes(full_service):
    t, bc, ar, stroke = full_service["elastic"]
    level = 300e3
    up = (t < 60.0) & (np.gradient(bc, t) > 0)
    down = (t > 60.0) & (np.gradient(bc, t) < 0)
    s_up = np.interp(level, bc[up], stroke[up])
    s_down = np.interp(level, bc[down][::-1], stroke[down][::-1])
    # the friction band's width in travel at a pressure past the contact: 2 x friction over both stiffnesses
    width = 2.0 * VP.bc_piston_friction_n / (VP.bc_release_spring_n_m + 1.0 / VP.bc_rigging_compliance_m_per_n)
    assert s_down - s_up == pytest.approx(width, rel=0.25)
    assert bc[-1] < 10e3 and stroke[-1] < 0.01                          # released: the piston back near its stop


def test_full_service_and_emergency_hold_the_study_equipments_reservoir_only_balance(full_service):
    """What the stand's full service and emergency are held to (no design figure of the 120-1 at 600 kPa found):
    the reservoir-only isothermal balance of the study's cylinder and reservoir, the volume following the pressure
    (control_valve.equalization_gauge_pa). Quick service II adds some pipe air in a service, so it lies above by a
    few kPa; an emergency empties the pipe first and lies within 2 kPa."""
    from ros_heavyhaul.physics.control_valve import equalization_gauge_pa
    balance = equalization_gauge_pa(VP, 600e3, AmbientParams().pressure_abs_pa)
    t, bc, _ar, _stroke = full_service["elastic"]
    service = bc[(t > 50.0) & (t < 60.0)].mean()
    # the balance is isothermal: the reservoir's air, cooled by its expansion, warms back over its thermal time
    # constant (20 s), the cylinder's faster (stirred by its fill): after 110 s 0.4 % of the difference is left
    t, bc, ar, _stroke = _stand("{t_s: 1.0, handle: emergency}", until_s=120.0)
    emergency = bc[t > 110.0].mean()
    assert np.abs(ar[t > 110.0] - bc[t > 110.0]).max() < 3e3           # reservoir and cylinder equalized
    assert 0.0 < service - balance < 8e3
    assert emergency == pytest.approx(balance, abs=2e3)


def _bisected(p_abs, vol_m3, stroke_m, v_min, v_max, v):
    """The balance by plain bisection to the last bit, as a reference."""
    lo0, hi0 = kern_valve._band(p_abs, v)
    out = stroke_m < lo0
    a, b = stroke_m, max(lo0 if out else hi0, 0.0)
    for _ in range(200):
        m = 0.5 * (a + b)
        if (kern_valve._balance_gap(m, p_abs, vol_m3, v_min, v_max, out, v) > 0.0) == out:
            a = m
        else:
            b = m
    return min(max(kern_valve.bc_volume_m3(v, max(0.5 * (a + b), 0.0)), v_min), v_max)


def test_the_piston_balance_holds_the_moved_air_at_the_bands_edge():
    """Over 400 states out of the friction band (filling past it, exhausting below it, at the step's volume
    limits): the travel found moves the air isentropically to a pressure whose band's edge is that travel
    (within BALANCE_TOL_M), the same volume as a bisection to the last bit (1e-9 relative), and a state inside
    the band keeps its volume."""
    v = _record()
    rng = np.random.default_rng(3)
    atm, G = v["pressure_abs_pa"], kern_valve.G
    moved = 0
    for _ in range(400):
        stroke = rng.uniform(0.0, 1.1 * VP.bc_stroke_m)
        vol = kern_valve.bc_volume_m3(v, stroke)
        p = atm + rng.uniform(0.0, 450e3)
        ratio = 1.0 + rng.choice([0.002, 0.05])
        v_min, v_max = vol / ratio, vol * ratio
        new = kern_valve.bc_piston_balance(p, vol, stroke, v_min, v_max, v)
        lo0, hi0 = kern_valve._band(p, v)
        if lo0 <= stroke <= hi0 or (stroke <= 0.0 and lo0 <= 0.0):
            assert new == vol
            continue
        moved += 1
        assert new == pytest.approx(_bisected(p, vol, stroke, v_min, v_max, v), rel=1e-9)
        if v_min < new < v_max and new > kern_valve.bc_volume_m3(v, 0.0):     # not held by a limit or the stop
            s = (new - kern_valve.bc_volume_m3(v, 0.0)) / v["bc_area_m2"]
            lo, hi = kern_valve._band(p * (vol / new) ** G, v)
            assert (lo if stroke < lo0 else hi) == pytest.approx(s, abs=10 * kern_valve.BALANCE_TOL_M)
    assert moved > 100
