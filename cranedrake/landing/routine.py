"""The landing routine (issue 28; the thesis's future work, ch 7: "a routine in the control
algorithm that will land the cargo safely on a lighter ship, which is moving relative to the
craneship"), as a Drake system that commands the hoist winch, and its lift-off.

It measures the gap g between the cargo's bottom and the deck under it, the height r of the
boom tip above the deck (the two ships' motion reference units give r and its rate; the hoist's
encoder and a camera or the rope's length, g; here the plant's), and the winch's paid-out
length L and rate L'. It records r every ``predictor_period`` from the start. Its phases
(``PHASES``):

1. ``lower``: measure the relative motion for ``MEAN_OVER_S``, then pay out at the winch's
   speed until the cargo's bottom is at the hover height
   above the deck's mean (g + mean(r) - r over the last ``MEAN_OVER_S``): ``hover_height``,
   or ``HOVER_SIGMAS`` standard deviations of the relative motion r recorded so far if that is
   more, so that the deck cannot rise into the hovering cargo.
2. ``hover``: hold; once ``window_s`` of r is recorded, fit the predictor
   (``landing.predictor``) and, every sample, predict r over the next seconds. Hanging still,
   the cargo keeps the gap g_h(t) = g + r(t) - r (the rope is stiff against the waves: its
   bounce is at sqrt(EA / (m L)), ten times their frequency). For a descent at speed v started
   s seconds from now the gap is g_h(t) - v (t - s) (the winch's start from rest at its
   acceleration included: ``travel``); its first zero is the touchdown, its slope there the
   touchdown speed (``touchdown_speeds``). The routine goes when starting now
   is within ``go_margin`` of the lowest touchdown speed it foresees within ``lookahead_s``
   (or after ``max_wait_s``): it touches down when the relative velocity is lowest.
3. ``descend``: pay out at ``descent_speed`` (with ``routine_ahc``, plus r', the tip's
   measured rate over the deck, so that the cargo nears the deck at v whatever the ships do:
   active heave compensation, within the winch's limits).
4. ``slack``: once the gap closes, pay out ``slack`` more at the winch's speed, so that the
   rope stays slack while the deck moves. It records L and r at the touchdown.
5. ``landed``: hold for ``dwell_s``; then (``lift_off``) choose the moment to lift. On the deck the
   rope's slack is sigma = (L - L_0) - (r - r_0) - L_0 W / EA (L_0, r_0 at the touchdown, when the
   rope was taut, stretched by the weight W that the crane's load cell reads). Hauling in at the
   lift speed v from s seconds from now, the hook stands z(t) = (r(t) - r) + v (t - s) - sigma above
   the cargo's resting place (``travel`` again): the cargo rests while z <= 0 and hangs z above the
   deck once lifted. A start is clear if z, once above 0, stays above 0 until it reaches the
   clearance (the hover height: the deck can no longer reach it); the least z on the way where z
   falls (the deck gaining on the cargo) is its margin against a re-hit, and z's rate as it passes 0
   is the speed at which the rope tightens, which the snap grows with (``lift_off_clearances``). A
   start is safe if its margin is ``SAFE_CLEARANCE`` (or, where no start foreseen within
   ``lookahead_s`` has that much, within ``LIFT_MARGIN`` of the widest: the lift that starts as the
   deck falls away from its crest, the offshore rule); the routine lifts when starting now is safe
   and the rope would tighten no faster than the lift speed (as from a still deck: heave
   compensation's snap) or than the gentlest safe start foreseen, within ``go_margin`` (or after
   ``max_wait_s``): the moment that avoids a re-hit, and then a snap.
6. ``lift``: haul in at ``lift_speed`` (with ``routine_ahc``, less r': the cargo leaves the
   deck at v whatever the ships do).
7. ``lifted``: hold, once the gap reaches the clearance.

``naive`` lowers at ``descent_speed`` from the start, without hovering, and lifts as soon as
its dwell is over; ``routine_ahc`` hovers only to measure, then descends and lifts
compensated.

**One statement of the routine.** Its state is one vector (``start_state``: the phase, its
start, L and r at the touchdown, the count of samples recorded, the control periods since the
start, then r's record) and its steps are plain functions of it (``command``, ``update``)
on the routine's numbers (``RoutineNumbers``), registered with numba: the LeafSystem calls
them at its periodic update and output, and the landing lanes (``lanes.landing``) call them
compiled.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from cranedrake.landing.predictor import ar_fit, ar_predict
from cranedrake.lanes.stepping import jitable
from cranedrake.params.landing import MODES, Hoist, LandingRoutine

PHASES = ("lower", "hover", "descend", "slack", "landed", "lift", "lifted")
LOWER, HOVER, DESCEND, SLACK, LANDED, LIFT, LIFTED = range(len(PHASES))
NAIVE, ROUTINE, ROUTINE_AHC = (MODES.index(m) for m in ("naive", "routine", "routine_ahc"))
#: ASSUMPTION: the record over which the cargo's mean height above the deck is taken [s]:
#: about one sea period.
MEAN_OVER_S = 10.0
#: ASSUMPTION: the hover height's least multiple of the relative motion's standard deviation
#: (a Gaussian motion passes 3 sigma once in about 370 crossings).
HOVER_SIGMAS = 3.0
#: ASSUMPTION: the least clearance [m] over the deck's next rises that makes a lift safe
#: (module docstring, phase 5): the rope's bounce after the snap (v / w_rope, about 0.05 m)
#: and the predictor's error a few seconds ahead, with room.
SAFE_CLEARANCE = 0.5
#: ASSUMPTION: where no lift is that safe, how close [m] to the widest least clearance it
#: foresees a lift must be.
LIFT_MARGIN = 0.1

# the state vector's head (``start_state``); r's record follows it
PHASE, SINCE, L_TOUCH, R_TOUCH, RECORDED, TICKS = range(6)
HEAD = 6


class RoutineNumbers(NamedTuple):
    """The routine's settings and its winch's limits as plain numbers (numba takes a
    NamedTuple): ``LandingRoutine``'s, with the mode as its index in ``MODES`` and the
    windows as sample counts."""

    mode: int
    hover_height: float
    descent_speed: float
    slack: float
    period: float
    dt: float  # the predictor's sample period
    order: int
    window: int  # samples
    decimation: int  # control periods a sample
    mean_samples: int  # MEAN_OVER_S in samples
    max_wait: float
    go_margin: float
    lookahead: int  # samples
    lift_off: bool
    dwell: float
    lift_speed: float
    winch_speed: float
    winch_acceleration: float
    strain: float  # the rope's static strain under the cargo, W / EA


def routine_numbers(routine: LandingRoutine, hoist: Hoist, weight: float) -> RoutineNumbers:
    """``RoutineNumbers`` of a routine on a hoist carrying ``weight`` [N] (the crane's load
    cell's reading)."""
    dt = routine.predictor_period
    return RoutineNumbers(
        mode=MODES.index(routine.mode),
        hover_height=float(routine.hover_height),
        descent_speed=float(routine.descent_speed),
        slack=float(routine.slack),
        period=float(routine.period),
        dt=float(dt),
        order=int(routine.predictor_order),
        window=routine.window_samples,
        decimation=routine.decimation,
        mean_samples=int(round(MEAN_OVER_S / dt)),
        max_wait=float(routine.max_wait_s),
        go_margin=float(routine.go_margin),
        lookahead=int(np.ceil(routine.lookahead_s / dt - 1e-9)),
        lift_off=bool(routine.lift_off),
        dwell=float(routine.dwell_s),
        lift_speed=float(routine.lift_speed),
        winch_speed=float(hoist.winch_speed),
        winch_acceleration=float(hoist.winch_acceleration),
        strain=float(weight / hoist.ea),
    )


def record_times(p: RoutineNumbers) -> np.ndarray:
    """The times [s] of the r samples the routine's record holds at the start when the
    motion was measured before it (``start_state``), oldest first: the samples ``update``
    takes are at t = m dt - period (m = 1, 2, ...), so those before the start are at
    -period - j dt (j = 0, 1, ...)."""
    return -p.period - p.dt * np.arange(p.window)[::-1]


def start_state(p: RoutineNumbers, before=None) -> np.ndarray:
    """The routine's state at the start (module docstring): ``descend`` for ``naive``,
    ``lower`` otherwise; ``before``: r at ``record_times`` (the ships' motion reference
    units measure the relative motion before the lift begins), or None for an empty
    record."""
    s = np.zeros(HEAD + p.window)
    s[PHASE] = DESCEND if p.mode == NAIVE else LOWER
    if before is not None:
        before = np.asarray(before, dtype=float)
        if before.shape != (p.window,) or not np.all(np.isfinite(before)):
            raise ValueError(f"before must be {p.window} finite samples of r; got {before.shape}")
        s[HEAD:] = before
        s[RECORDED] = p.window
    return s


def travel(tau, speed, acceleration):
    """The winch's run [m] ``tau`` seconds after it starts from rest toward ``speed`` at its
    ``acceleration``: a tau^2 / 2, then v tau - v^2 / (2 a)."""
    if tau <= 0.0:
        return 0.0
    ramp = speed / acceleration
    if tau < ramp:
        return 0.5 * acceleration * tau * tau
    return speed * tau - 0.5 * speed * ramp


def touchdown_speeds(hover_gap, dt, speed, acceleration, count):
    """For a descent at ``speed`` (from rest, at the winch's ``acceleration``: ``travel``)
    started at each of the first ``count`` samples of the predicted ``hover_gap`` (sampled
    every ``dt``), the speed at which the gap g_h(t) - travel(t - s) closes (its first zero,
    between samples): the descent's speed there less g_h'. NaN where it does not close within
    the prediction."""
    g = hover_gap
    out = np.full(count, np.nan)
    for s in range(count):
        if g[s] <= 0.0:
            continue
        for k in range(s + 1, g.shape[0]):
            if g[k] - travel((k - s) * dt, speed, acceleration) <= 0.0:
                v = min(speed, acceleration * (k - s) * dt)
                out[s] = v - (g[k] - g[k - 1]) / dt
                break
    return out


def lift_off_clearances(relative, dt, slack, speed, acceleration, clearance, count):
    """For a lift at ``speed`` (from rest: ``travel``) started at each of the first ``count``
    samples of the predicted ``relative`` motion r (sampled every ``dt``; r[0] now) with the rope's
    ``slack`` now (module docstring, phase 5), (2, count): the least height of the cargo's bottom
    above the deck where the deck gains on it, between its lift-off and its reaching ``clearance``
    (inf where it rises all the way; NaN where it would fall back to the deck, a re-hit, or not
    reach the clearance within the prediction), and the speed at which the rope tightens as it lifts
    (the snap grows with it). The hook's height over the cargo's resting place is z(t) = (r(t) - r)
    + travel(t - s) - sigma: the cargo rests while z <= 0 and hangs at z above the deck once
    lifted."""
    r = relative
    n = r.shape[0]
    out = np.full((2, count), np.nan)
    for s in range(count):
        lifted, least, before = False, np.inf, 0.0
        for k in range(s, n):
            z = (r[k] - r[0]) + travel((k - s) * dt, speed, acceleration) - slack
            if not lifted:
                lifted = z > 0.0
                if lifted and k > s:
                    out[1, s] = (z - before) / dt
                elif lifted and k + 1 < n:  # taut already: the rate ahead
                    ahead = (r[k + 1] - r[0]) + travel((k + 1 - s) * dt, speed, acceleration)
                    out[1, s] = (ahead - slack - z) / dt
                before = z
            elif z <= 0.0:
                break  # a re-hit
            else:
                if z < before:  # the deck gaining on the cargo
                    least = min(least, z)
                before = z
            if lifted and z >= clearance:
                out[0, s] = least
                break
        if np.isnan(out[0, s]):
            out[1, s] = np.nan
    return out


def _record(s, p):
    """r's record, oldest first (a view into the state)."""
    return s[HEAD : HEAD + p.window]


def _recent(s, p, n):
    """The last ``n`` samples of r's record."""
    return s[HEAD + p.window - n : HEAD + p.window]


def hover_height(s, p) -> float:
    """``hover_height``, or ``HOVER_SIGMAS`` sigma of the r recorded so far if more: the
    hover height, and the lift's clearance."""
    n = int(s[RECORDED])
    if n < 2:
        return p.hover_height
    return max(p.hover_height, HOVER_SIGMAS * np.std(_recent(s, p, n)))


def mean_gap(s, g, rel, p) -> float:
    """The cargo's mean height above the deck: g + mean(r) - r over the last ``MEAN_OVER_S``
    recorded (the deck's motion averaged out); g itself until that much is recorded."""
    if int(s[RECORDED]) < p.mean_samples:
        return g
    return g + np.mean(_recent(s, p, p.mean_samples)) - rel


def _prediction(s, rel, p, steps):
    """r now and the AR model's next ``steps`` samples of it."""
    history = _record(s, p)
    a = ar_fit(history, p.order)
    out = np.empty(steps + 1)
    out[0] = rel
    out[1:] = ar_predict(history, a, steps)
    return out


def _best_is_now(values, margin) -> bool:
    """Starting now is possible and within ``margin`` of the best start foreseen."""
    if not np.isfinite(values[0]):
        return False
    return values[0] >= np.nanmax(values) - margin


def go_down(s, g, rel, p) -> bool:
    """Hovering: is now the moment to descend (module docstring, phase 2)?"""
    descent = max(mean_gap(s, g, rel, p), p.hover_height) / p.descent_speed
    count = p.lookahead + 1
    steps = count + int(np.ceil(2.0 * descent / p.dt)) + 2
    hover_gap = g + _prediction(s, rel, p, steps) - rel
    speeds = touchdown_speeds(hover_gap, p.dt, p.descent_speed, p.winch_acceleration, count)
    return _best_is_now(-speeds, p.go_margin)  # the lowest touchdown speed is the best


def go_up(s, rel, length, p) -> bool:
    """On the deck: is now the moment to lift (module docstring, phase 5)?"""
    # the chord at the touchdown was L_0 stretched by the weight: L_0 (1 + W / EA)
    slack = (length - s[L_TOUCH]) - (rel - s[R_TOUCH]) - s[L_TOUCH] * p.strain
    clearance = hover_height(s, p)
    rise = (max(slack, 0.0) + clearance) / p.lift_speed
    count = p.lookahead + 1
    steps = count + int(np.ceil(2.0 * rise / p.dt)) + 2
    least, tightening = lift_off_clearances(
        _prediction(s, rel, p, steps), p.dt, slack, p.lift_speed, p.winch_acceleration,
        clearance, count,
    )  # fmt: skip
    if np.isnan(least[0]) or np.isnan(tightening[0]):
        return False
    # NaN: not safe
    safe = (least >= min(SAFE_CLEARANCE, np.nanmax(least) - LIFT_MARGIN)) & np.isfinite(tightening)
    # and the rope tightening no faster than the winch alone would tighten it from a still
    # deck (heave compensation's snap), or as gently as any safe start foreseen
    return bool(safe[0]) and tightening[0] <= (
        max(p.lift_speed, np.min(tightening[safe])) + p.go_margin
    )


def command(s, rel_rate, p) -> float:
    """The winch's commanded pay-out rate [m/s] (positive lowers) in the routine's state
    ``s``, with the tip's measured rate over the deck ``rel_rate`` (module docstring)."""
    phase = int(s[PHASE])
    u = 0.0
    if phase == LOWER:  # after MEAN_OVER_S of the relative motion is measured
        if int(s[RECORDED]) >= p.mean_samples:
            u = p.winch_speed
    elif phase == DESCEND:
        u = p.descent_speed
        if p.mode == ROUTINE_AHC:
            u += rel_rate
    elif phase == SLACK:
        u = p.winch_speed
    elif phase == LIFT:
        u = -p.lift_speed
        if p.mode == ROUTINE_AHC:
            u += rel_rate
    return u


def update(s, t, g, rel, length, length_rate, p) -> None:
    """The routine's periodic step at time ``t``, in place on its state ``s``, from the gap
    ``g``, the tip's height over the deck ``rel`` and the winch's ``length`` and rate
    (module docstring)."""
    s[TICKS] += 1  # control periods since the start
    sample = int(s[TICKS]) % p.decimation == 0
    if sample:  # record r
        w = p.window
        for k in range(w - 1):
            s[HEAD + k] = s[HEAD + k + 1]
        s[HEAD + w - 1] = rel
        s[RECORDED] = min(s[RECORDED] + 1, w)
    phase = int(s[PHASE])
    full = int(s[RECORDED]) >= p.window
    # the winch's stopping distance, L'^2 / (2 A), so that it comes to rest at the height
    stopping = length_rate * length_rate / (2.0 * p.winch_acceleration)
    if phase == LOWER:
        measured = int(s[RECORDED]) >= p.mean_samples
        if measured and mean_gap(s, g, rel, p) - stopping <= hover_height(s, p):
            s[PHASE], s[SINCE] = HOVER, t
    elif phase == HOVER:
        if full and sample:
            if p.mode == ROUTINE_AHC or t - s[SINCE] >= p.max_wait or go_down(s, g, rel, p):
                s[PHASE], s[SINCE] = DESCEND, t
    elif phase == DESCEND:
        if g <= 0.0:
            s[PHASE], s[SINCE], s[L_TOUCH], s[R_TOUCH] = SLACK, t, length, rel
    elif phase == SLACK:
        if length - s[L_TOUCH] >= p.slack:
            s[PHASE], s[SINCE] = LANDED, t
    elif phase == LANDED:
        waited = t - s[SINCE] - p.dwell
        if p.lift_off and waited >= 0.0:
            if p.mode != ROUTINE:
                s[PHASE], s[SINCE] = LIFT, t
            elif full and sample and (waited >= p.max_wait or go_up(s, rel, length, p)):
                s[PHASE], s[SINCE] = LIFT, t
    elif phase == LIFT:
        if g >= hover_height(s, p):
            s[PHASE], s[SINCE] = LIFTED, t


jitable(
    travel, touchdown_speeds, lift_off_clearances, _record, _recent, hover_height, mean_gap,
    _prediction, _best_is_now, go_down, go_up, command, update,
)  # fmt: skip


class LandingRoutineController(LeafSystem):
    """The landing routine (module docstring), a discrete system at the routine's period.

    Input ports: ``gap`` [g, g'] (the cargo's bottom above the deck [m, m/s]); ``relative``
    [r, r'] (the boom tip above the deck [m, m/s]); ``paid_out`` [L, L'] (the winch [m,
    m/s]). ``weight`` [N]: the cargo's, as the crane's load cell reads it; ``before``: the
    record of r before the start (``start_state``). Output ports:
    ``winch_command`` [u] (the pay-out rate [m/s], positive lowers); ``phase`` [index into
    ``PHASES``]. Not for linearisation: a hybrid controller (doubles
    only).
    """

    def __init__(self, routine: LandingRoutine, hoist: Hoist, weight: float, before=None):
        super().__init__()
        if not isinstance(routine, LandingRoutine):
            raise TypeError(f"routine must be a LandingRoutine; got {type(routine).__name__}")
        self.routine, self.hoist = routine, hoist
        self.numbers = routine_numbers(routine, hoist, weight)
        self.gap_input = self.DeclareVectorInputPort("gap", 2)
        self.relative_input = self.DeclareVectorInputPort("relative", 2)
        self.paid_out_input = self.DeclareVectorInputPort("paid_out", 2)
        self._state = self.DeclareDiscreteState(start_state(self.numbers, before))
        self.DeclarePeriodicDiscreteUpdateEvent(routine.period, 0.0, self._update)
        self.command_output = self.DeclareVectorOutputPort("winch_command", 1, self._command)
        self.phase_output = self.DeclareVectorOutputPort(
            "phase", 1, lambda ctx, out: out.SetAtIndex(0, ctx.get_discrete_state(0)[PHASE])
        )

    def _command(self, context, output: BasicVector):
        s = context.get_discrete_state(self._state).get_value()
        output.SetAtIndex(0, command(s, self.relative_input.Eval(context)[1], self.numbers))

    def _update(self, context, discrete_state):
        s = context.get_discrete_state(self._state).get_value().copy()
        g = self.gap_input.Eval(context)[0]
        rel = self.relative_input.Eval(context)[0]
        length, length_rate = self.paid_out_input.Eval(context)
        update(s, context.get_time(), g, rel, length, length_rate, self.numbers)
        discrete_state.get_mutable_vector(self._state).SetFromVector(s)
