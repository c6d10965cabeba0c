"""The landing routine (``landing.routine``) and one landing (``builders.landing``): the
touchdown speeds of a planned descent against the closed form on a sinusoidal deck, and
landings on a raft in a one-component sea: the routine touches down at the lowest speed the
deck allows (v - A w, the deck falling fastest), the compensated descent at its own speed,
every phase in its order; the scene's bad inputs refused by name."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from cranedrake.builders.landing import LOG_PERIOD, LandingScene, simulate_landing
from cranedrake.landing.routine import PHASES, lift_off_clearances, touchdown_speeds
from cranedrake.params import ParameterError
from cranedrake.params.landing import Container, Hoist, LandingRoutine
from cranedrake.seas import rao
from cranedrake.seas.rao import RaoTable
from cranedrake.seas.waves import WaveComponents

AMPLITUDE, OMEGA = 0.3, 2 * math.pi / 8.0  # the deck's heave: A w = 0.236 m/s
FAST = LandingRoutine(window_s=30.0, predictor_order=6, max_wait_s=60.0)
HOIST = replace(Hoist(), winch_speed=1.5, winch_acceleration=1.0)  # room to compensate


def _tables():
    base = rao.tacs1_proxy()
    still = RaoTable(
        omega=base.omega, heading=base.heading, rao=np.zeros_like(base.rao), name="still"
    )
    r = np.zeros_like(base.rao)
    r[2] = -1.0  # a raft: z = -eta
    return still, RaoTable(omega=base.omega, heading=base.heading, rao=r, name="raft")


def _sea():
    return WaveComponents(
        omega=np.array([OMEGA]), amplitude=np.array([AMPLITUDE]), phase=np.array([0.3]),
        heading=np.array([math.pi / 2]), bin_width=0.01,
    )  # fmt: skip


def test_a_planned_descent_s_touchdown_speed_is_the_closed_form():
    """g_h(t) = 2 + A sin(w t): a descent at v from t_s closes the gap at the root of
    g_h(t) - v (t - t_s), at the speed v - A w cos(w t)."""
    dt, v = 0.005, 0.5
    t = np.arange(0, 40, dt)
    g = 2.0 + AMPLITUDE * np.sin(OMEGA * t)
    starts = [0, 400, 900]
    got = touchdown_speeds(g, dt, v, math.inf, 901)[starts]  # no ramp
    for s, speed in zip(starts, got, strict=True):
        ts = s * dt

        def gap(x, ts=ts):
            return 2 + AMPLITUDE * math.sin(OMEGA * x) - v * (x - ts)

        root = brentq(gap, ts, ts + 20)
        assert speed == pytest.approx(v - AMPLITUDE * OMEGA * math.cos(OMEGA * root), abs=2e-3)


@pytest.fixture(scope="module")
def landings():
    still, raft = _tables()
    scene = LandingScene(start_height=4.0)
    return {
        mode: simulate_landing(
            _sea(), still, raft, 100.0, scene, hoist=HOIST, routine=replace(FAST, mode=mode)
        )  # fmt: skip
        for mode in ("naive", "routine", "routine_ahc")
    }


def test_the_routine_touches_down_when_the_deck_falls_fastest(landings):
    """On the raft's sinusoidal deck: the routine's touchdown speed is the least a descent at
    v allows, v - A w (the deck falling fastest), give or take what the routine and the
    physics leave: its go margin above, and the rope's bounce that the winch's start excites
    (at most its acceleration over the rope's frequency, a / w_v) either way; the compensated
    descent meets the deck at its own descent speed, give or take that bounce and the winch's
    lag against the deck (A w times w / K); the naive descent, at whatever phase it arrives,
    no slower than that least speed less the bounce."""
    v = FAST.descent_speed
    ahc = landings["routine_ahc"]
    paid = ahc.state[4, np.flatnonzero(ahc.phase == PHASES.index("slack"))[0]]
    bounce = HOIST.winch_acceleration / math.sqrt(HOIST.ea / (Container().mass * paid))
    routine = landings["routine"].metrics["impact_speed_m_s"]
    least = v - AMPLITUDE * OMEGA
    assert least - bounce <= routine <= least + FAST.go_margin + bounce
    slack = bounce + AMPLITUDE * OMEGA * OMEGA / HOIST.winch_gain
    assert abs(ahc.metrics["impact_speed_m_s"] - v) <= slack
    assert landings["naive"].metrics["impact_speed_m_s"] >= least - bounce
    for rec in landings.values():
        assert rec.metrics["landed"]


def test_the_routine_goes_through_its_phases_in_order(landings):
    rec = landings["routine"]
    seen = [int(p) for p in rec.phase]
    order = [p for i, p in enumerate(seen) if i == 0 or p != seen[i - 1]]
    assert order == list(range(len(PHASES)))  # lower, ..., landed, lift, lifted
    landed = np.flatnonzero(rec.phase == PHASES.index("landed"))
    touch = np.flatnonzero(rec.phase == PHASES.index("slack"))[0]
    assert rec.state[4, landed[0]] - rec.state[4, touch] == pytest.approx(FAST.slack, abs=0.1)
    # the rope slack while landed: the deck carries the weight
    assert rec.loads[0, landed[-1]] == 0.0 and rec.loads[1, landed[-1]] > 0.0
    # it rests its dwell at least, then lifts clear of the deck and holds there
    assert rec.t[landed[-1]] - rec.t[landed[0]] >= FAST.dwell_s - LOG_PERIOD - 1e-9
    m = rec.metrics
    assert m["lifted"] and not m["rehit"] and m["liftoff_time_s"] > m["lift_start_s"]
    lifted = rec.phase == PHASES.index("lifted")
    assert np.all(rec.loads[1, lifted] == 0.0) and rec.gap[0, lifted][0] >= FAST.hover_height
    assert landings["naive"].phase[0] == PHASES.index("descend")  # no hover
    # EN 13852-1's form with K_H = 1: the raft's deck heaves A w sin, 2 sigma = sqrt(2) A w
    m = rec.metrics
    assert m["tip_velocity_significant_m_s"] == 0.0  # the crane ship does not move
    assert m["deck_velocity_significant_m_s"] == pytest.approx(
        math.sqrt(2) * AMPLITUDE * OMEGA, rel=0.02
    )
    assert m["required_hoist_speed_kh1_m_s"] == pytest.approx(m["deck_velocity_significant_m_s"])


def test_bad_scenes_and_routines_are_refused_by_name():
    with pytest.raises(ParameterError, match="landing_point"):
        LandingScene(lighter=(0.0, 45.0, 0.0))  # not under the tip
    with pytest.raises(ParameterError, match="start_height"):
        LandingScene(start_height=40.0)  # above the tip
    with pytest.raises(ParameterError, match="hover_height"):
        LandingRoutine(hover_height=-1.0)  # below the deck
    with pytest.raises(ParameterError, match="winch_speed"):
        Hoist(winch_speed=0.0)
    with pytest.raises(ParameterError, match="mode"):
        LandingRoutine(mode="drop")
    with pytest.raises(ParameterError, match="predictor_period"):
        LandingRoutine(period=0.3, predictor_period=0.5)


def test_the_hover_clears_a_deck_that_heaves_more_than_the_hover_height():
    """A raft heaving 1.5 m (sigma 1.06 m) under a 1 m hover height: the routine hovers at
    3 sigma of the motion it recorded instead, and first touches the deck while descending,
    not when the deck rises into it."""
    still, raft = _tables()
    sea = replace(_sea(), amplitude=np.array([1.5]))
    rec = simulate_landing(
        sea, still, raft, 60.0, LandingScene(start_height=8.0), hoist=HOIST,
        routine=replace(FAST, hover_height=1.0),
    )  # fmt: skip
    assert rec.metrics["touchdown_phase"] == "descend"
    hover = rec.phase == PHASES.index("hover")
    mean_gap = np.mean(rec.gap[0][hover])
    assert mean_gap >= 3 * 1.5 / math.sqrt(2) * 0.9  # about 3 sigma (the recorded estimate)


def test_a_planned_lift_s_clearance_and_tightening_by_hand():
    """On a still deck (r constant) a lift at v with slack sigma goes taut after sigma / v,
    the rope tightening at v, and the cargo rises all the way (no dip: an infinite margin).
    Lifted as the deck falls, r = r_0 + A sin(w t): the hook stands z = A sin(w t) + v t -
    sigma above the deck, which gains on it where w A cos(w t) < -v: with A = 1 m (8 s) its
    least height there is the minimum of z, by hand; with A = 3 m it falls back to 0 before
    it clears 5 m (a re-hit: NaN). A rope already taut tightens at the rate ahead."""
    dt, v, sigma = 0.01, 0.5, 0.05
    still = np.full(4000, 20.0)
    least, tight = lift_off_clearances(still, dt, 1.0, v, math.inf, 2.0, 3)
    assert np.all(np.isinf(least))
    np.testing.assert_allclose(tight, v, rtol=1e-9)
    w = 2 * math.pi / 8.0
    t = np.arange(4000) * dt
    least, _ = lift_off_clearances(20.0 + np.sin(w * t), dt, sigma, v, math.inf, 3.0, 1)
    dip = 2 * math.pi - math.acos(-v / w)  # w t where z' = 0, z at its minimum
    want = math.sin(dip) + v * dip / w - sigma
    assert least[0] == pytest.approx(want, abs=1e-3)
    least, _ = lift_off_clearances(20.0 + 3.0 * np.sin(w * t), dt, sigma, v, math.inf, 5.0, 1)
    assert np.isnan(least[0])
    _, tight = lift_off_clearances(still, dt, -0.2, v, math.inf, 2.0, 1)
    assert tight[0] == pytest.approx(v)
