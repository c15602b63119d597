"""The connection law (draft_gear.py): free slack, loading/unloading hysteresis through the stated
transition law (force moves at the transitional stiffness and is clamped between the two curves), lock past
full travel, and the energy a closed cycle dissipates."""

import numpy as np
import pytest

from ros_heavyhaul.draft_gear import Connections, GearCurve
from ros_heavyhaul.kern_dynamics import connection_force

TRAVEL = 0.083
CURVE = GearCurve.power_law(preload_n=200e3, max_force_n=2270e3, travel_m=TRAVEL, unloading_ratio=0.3,
                            lock_stiffness_n_m=5e8)
K_T = 2e8
SLACK = 0.010            # total free slack of the connection
GEARS = 2


def law():
    conn = Connections(np.array([SLACK]), CURVE, gears=GEARS, transition_stiffness_n_m=K_T, damping_n_s_m=0.0)
    slack_half, gears, travel, gh, load, unload, k_lock, k_t, damp, g, d, s = conn.kernel_args()

    def force(e):
        return connection_force(e, 0.0, 0, slack_half, 1.0 / gears, travel, 1.0 / gh, load, unload, k_lock, k_t,
                                damp, g, d, s)
    return force


def loading(d):
    return np.interp(d, CURVE.deflection_m, CURVE.loading_n)


def unloading(d):
    return np.interp(d, CURVE.deflection_m, CURVE.unloading_n)


def gear_deflection(e):
    return (abs(e) - SLACK / 2) / GEARS


def test_free_slack_carries_no_force():
    f = law()
    assert all(f(e) == 0.0 for e in np.linspace(-SLACK / 2, SLACK / 2, 11))


def test_loading_follows_the_loading_curve_in_draft_and_buff():
    for sign in (1.0, -1.0):
        f = law()
        e_path = sign * np.linspace(SLACK / 2, SLACK / 2 + GEARS * 0.06, 3001)
        forces = np.array([f(e) for e in e_path])
        d = gear_deflection(e_path[-1])
        assert forces[-1] == pytest.approx(sign * loading(d), rel=1e-3)        # tension positive
        assert np.all(np.diff(sign * forces) >= 0)                              # monotonic while loading


def test_reversal_drops_at_the_transitional_stiffness_then_follows_unloading():
    f = law()
    top = SLACK / 2 + GEARS * 0.06
    for e in np.linspace(SLACK / 2, top, 3001):
        g_top = f(e)
    # a small step back: the force drops by k_t times the gear's deflection change (stick), not to the curve
    step = GEARS * 1e-4
    assert g_top - f(top - step) == pytest.approx(K_T * 1e-4, rel=1e-6)
    # far enough back it lies on the unloading curve and follows it
    e_back = np.linspace(top - step, SLACK / 2 + GEARS * 0.03, 2001)
    for e in e_back:
        g = f(e)
    assert g == pytest.approx(unloading(gear_deflection(e_back[-1])), rel=1e-3)
    # reloading climbs at k_t from the unloading curve back to the loading curve
    g_re = f(e_back[-1] + step)
    assert g_re - g == pytest.approx(K_T * 1e-4, rel=1e-6)
    assert g_re < loading(gear_deflection(e_back[-1] + step))


def test_lock_past_full_travel():
    f = law()
    e_full = SLACK / 2 + GEARS * TRAVEL
    for e in np.linspace(SLACK / 2, e_full + GEARS * 1e-3, 5001):
        g = f(e)
    assert g == pytest.approx(loading(TRAVEL) + 5e8 * 1e-3, rel=1e-3)


def test_a_closed_cycle_dissipates_the_area_between_the_curves_less_the_transition_corners():
    f = law()
    e_top = SLACK / 2 + GEARS * TRAVEL
    path = np.concatenate([np.linspace(SLACK / 2, e_top, 20001), np.linspace(e_top, SLACK / 2, 20001)])
    forces = np.array([f(e) for e in path])
    work = np.sum(0.5 * (forces[1:] + forces[:-1]) * np.diff(path))       # into the connection
    d = np.linspace(0.0, TRAVEL, 4001)
    area = GEARS * np.trapezoid(loading(d) - unloading(d), d)
    # the transition law cuts two corners off the loop, each a triangle of slope k_t: at the top the drop
    # from the loading to the unloading curve, at the start the climb from zero to the preload
    drop, preload = loading(TRAVEL) - unloading(TRAVEL), CURVE.loading_n[1]
    corners = GEARS * 0.5 * (drop ** 2 + preload ** 2) / K_T
    assert work < area
    assert work == pytest.approx(area - corners, rel=0.02)
