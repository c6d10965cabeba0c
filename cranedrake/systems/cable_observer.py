"""An observer for the cable angle (issue 25): a Kalman filter on the linearised pendulum on a
moving tip that fuses the boom-pivot encoder, the boom-tip encoder and the roll sensor (the
scale model's tilt sensor), and gives the delayed-feedback law the cable angle and the roll
with their rates.

Why. The experiment's computer rebuilds the cable angle as theta = phi + alpha_m + beta_m (the
tip encoder reads phi = theta - alpha - beta): the tilt sensor's noise (0.1 deg a reading) and
lag (0.3 s) on the calibrated model enter theta and the law's cancellation one for one. The
pendulum's own dynamics say which part of phi is the cable and which the roll.

The model (continuous, linear about the level ship and the law's resting boom angle beta_0,
b = beta - beta_0; x_c is the cargo's inertial horizontal position about the resting tip's):

    x_c'' = -(g / l) (x_c - t_a alpha - t_b b) + n_c     the pendulum on the tip (eq 5.2 lin.)
    alpha'' = -w_r^2 alpha - 2 zeta w_r alpha' + n_a     the roll's wave filter
    a_f' = (alpha - a_f) / T_lag                         the roll sensor's lag (if any)
    b'' = n_b                                            the boom, a random walk in rate

with t_a = d x_P / d alpha and t_b = d x_P / d beta the tip's levers (``tip_motion``'s velocity
at unit rates: the plant's own kinematics, eq 5.12), so theta = (x_c - t_a alpha - t_b b) / l.
The measurements, each with the noise of its sensor:

    boom encoder    beta_0 + b                                 (res^2 / 12)
    tip encoder     theta - alpha - beta_0 - b                 (res^2 / 12)
    roll sensor     a_f (alpha without a lag)                  (its noise^2)

Discretisation at the computer's loop period h: Van Loan's method (the process noise's
covariance with the transition; the tests check the transition against Drake's
``DiscreteTimeApproximation``). The encoders are read every loop, the tilt sensor every m
loops (m = its period / h, a whole number): the steady-state Kalman gain is then periodic,
one gain per phase (loops since the last roll reading), from the Riccati recursion iterated
to convergence; with m = 1 it is Drake's ``DiscreteTimeSteadyStateKalmanFilter``.

Timing. Each loop the computer reads what the sensors hold: the encoders' readings of the
previous loop and the tilt sensor's last reading. The observer's estimate is of that instant,
the same instant the raw rebuild gives (its outputs correct the stored estimate with the held
readings): the filter changes what is estimated, not when.

``observer_update`` and ``observer_estimate`` are the one statement of the filter's step, for
the LeafSystem (``CableAngleObserver``) and the experiment's lanes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from pydrake.systems.estimators import DiscreteTimeSteadyStateKalmanFilter
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake._scalar import value_of as _value
from cranedrake.params import Crane, Sensors
from cranedrake.params._checks import require, whole_multiple
from cranedrake.params.observer import CableObserver
from cranedrake.physics.kinematics import tip_motion

#: The filter's states.
XC, VC, ALPHA, ALPHA_RATE, LAG, BOOM, BOOM_RATE = range(7)
N_STATES = 7
#: The measurements, in this order in ``y``.
Y_BOOM, Y_CABLE, Y_ROLL = range(3)
N_MEASUREMENTS = 3
#: The estimate: theta, theta', alpha, alpha'.
N_ESTIMATE = 4
#: The floor of a measurement's noise [rad] (an exact sensor: the gain stays finite).
NOISE_FLOOR = 1e-6
#: The Riccati recursion's convergence (relative change of the gains over one cycle) and its
#: limit of cycles.
RICCATI_TOLERANCE = 1e-12
RICCATI_CYCLES = 100_000


def tip_levers(crane: Crane, beta0: float) -> tuple:
    """(t_a, t_b): d x_P / d alpha and d x_P / d beta at the level ship and boom angle
    ``beta0``, from ``tip_motion`` (eq 5.12) at unit roll rate and unit boom rate."""
    b = crane.boom
    still = (0.0, 0.0, 0.0)
    t_a = tip_motion(
        (0.0, 1.0, 0.0), still, (beta0, 0.0, 0.0), b.pivot_distance, b.pivot_angle, b.length
    )[2]
    t_b = tip_motion(still, still, (beta0, 1.0, 0.0), b.pivot_distance, b.pivot_angle, b.length)[2]
    return float(t_a), float(t_b)


@dataclass(frozen=True)
class ObserverDesign:
    """The designed filter: the discrete transition ``ad`` (7 x 7), the measurement matrix
    ``c`` (3 x 7) and offsets ``c0`` (y = c z + c0), the periodic gains ``gains`` (m, 7, 3; the
    roll column zero except at phase 0), the estimate's map ``e`` (4 x 7: theta, theta', alpha,
    alpha'), the loop period, the roll sensor's period in loops ``m`` (1: read every loop) and
    in seconds ``roll_period`` (None: every loop), the boom angle ``beta0`` it is linearised
    about, the continuous model (``a``, the noise input ``g``, its intensities ``q``), the
    discrete process noise ``wd`` and the measurements' variances ``v``."""

    ad: np.ndarray
    c: np.ndarray
    c0: np.ndarray
    gains: np.ndarray
    e: np.ndarray
    period: float
    m: int
    roll_period: float | None
    beta0: float
    a: np.ndarray
    g: np.ndarray
    q: np.ndarray
    wd: np.ndarray
    v: np.ndarray

    def initial_state(self, theta0: float = 0.0, beta: float | None = None) -> np.ndarray:
        """The stored state that makes the first loop's prior the resting ship with the cable
        at ``theta0`` and the boom at ``beta`` (default beta_0): ``ad^-1`` of it."""
        b = 0.0 if beta is None else beta - self.beta0
        z0 = np.zeros(N_STATES)
        z0[BOOM] = b
        # theta = (x_c - t_b b) / l on a level ship: x_c from the estimate's own map.
        z0[XC] = (theta0 - self.e[0, BOOM] * b) / self.e[0, XC]
        return np.linalg.solve(self.ad, z0)


def van_loan(a: np.ndarray, gqg: np.ndarray, period: float) -> tuple:
    """(A_d, W_d) of x' = A x + w, E[w w'] = G Q G' delta: A_d = e^{A h}, W_d = int_0^h e^{A s}
    G Q G' e^{A' s} ds, by Van Loan's block exponential (Van Loan, IEEE TAC 23, 1978)."""
    n = a.shape[0]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -a
    block[:n, n:] = gqg
    block[n:, n:] = a.T
    f = scipy.linalg.expm(block * period)
    ad = f[n:, n:].T
    wd = ad @ f[:n, n:]
    return ad, 0.5 * (wd + wd.T)


def periodic_gains(ad, wd, c, v, m: int) -> np.ndarray:
    """The steady-state gains of the Kalman filter whose roll row (``Y_ROLL``) is measured at
    phase 0 of every m steps and the other rows at every step (``riccati_cycle``). With m = 1
    it is Drake's ``DiscreteTimeSteadyStateKalmanFilter`` (its predictor gain L = A_d K).
    Returns (m, n, 3)."""
    if m == 1:
        predictor = DiscreteTimeSteadyStateKalmanFilter(ad, c, wd, v)
        return np.linalg.solve(ad, predictor)[None, :, :]
    return riccati_cycle(ad, wd, c, v, m)[0]


def riccati_cycle(ad, wd, c, v, m: int) -> tuple:
    """(gains (m, n, 3), posterior covariances (m, n, n)) of the periodic filter: K_p = P_p
    C_p' (C_p P_p C_p' + V_p)^-1, P_p the prior covariance at phase p (C_p: every row at
    phase 0, the encoders' alone at the others), from the Riccati recursion (Joseph form)
    iterated until the gains of one cycle repeat (``RICCATI_TOLERANCE``)."""
    n = ad.shape[0]
    p = wd.copy()
    eye = np.eye(n)
    last = None
    for _ in range(RICCATI_CYCLES):
        gains = np.zeros((m, n, c.shape[0]))
        posteriors = np.zeros((m, n, n))
        for phase in range(m):
            rows = [Y_BOOM, Y_CABLE, Y_ROLL] if phase == 0 else [Y_BOOM, Y_CABLE]
            cp, vp = c[rows], v[np.ix_(rows, rows)]
            k = p @ cp.T @ np.linalg.inv(cp @ p @ cp.T + vp)
            gains[phase][:, rows] = k
            joseph = eye - k @ cp
            posteriors[phase] = joseph @ p @ joseph.T + k @ vp @ k.T
            p = ad @ posteriors[phase] @ ad.T + wd
            p = 0.5 * (p + p.T)
        if last is not None:
            change = np.max(np.abs(gains - last)) / max(np.max(np.abs(gains)), 1e-300)
            if change < RICCATI_TOLERANCE:
                return gains, posteriors
        last = gains
    raise RuntimeError(
        f"the observer's Riccati recursion did not converge in {RICCATI_CYCLES} cycles"
    )


def posterior_covariances(design: ObserverDesign) -> np.ndarray:
    """The estimate's error covariance after each phase's correction (m, n, n)."""
    return riccati_cycle(design.ad, design.wd, design.c, design.v, design.m)[1]


def design_observer(
    crane: Crane,
    spec: CableObserver,
    period: float,
    encoder_resolution: float | None,
    roll_lag: float | None,
    roll_noise: float | None,
    roll_period: float | None,
    beta0: float | None = None,
) -> ObserverDesign:
    """The filter of the module docstring for ``crane`` about the boom angle ``beta0``
    (default the nominal luff angle), run every ``period`` [s] on encoders of
    ``encoder_resolution`` [rad] and a roll sensor with a first-order ``roll_lag`` [s],
    ``roll_noise`` [rad per reading] and a reading every ``roll_period`` [s] (None: each loop;
    otherwise a whole number of loops)."""
    require(math.isfinite(period) and period > 0, "observer period", "> 0 s", period, "period")
    if roll_period is None:
        m = 1
    else:
        require(
            math.isfinite(roll_period)
            and roll_period >= period
            and whole_multiple(roll_period, period),
            "the roll sensor's period",
            f"a whole number of the observer's {period:g} s loops",
            roll_period,
            "tilt_sample_rate",
        )
        m = int(round(roll_period / period))
    beta0 = crane.boom.luff_angle if beta0 is None else beta0
    l, g = crane.cargo.cable_length, crane.cargo.gravity
    t_a, t_b = tip_levers(crane, beta0)
    w, zeta = spec.roll_frequency, spec.roll_damping
    a = np.zeros((N_STATES, N_STATES))
    a[XC, VC] = 1.0
    a[VC, XC] = -g / l
    a[VC, ALPHA] = g / l * t_a
    a[VC, BOOM] = g / l * t_b
    a[ALPHA, ALPHA_RATE] = 1.0
    a[ALPHA_RATE, ALPHA] = -(w**2)
    a[ALPHA_RATE, ALPHA_RATE] = -2.0 * zeta * w
    # The sensor's lag; without one the state is a stable mode nothing drives or reads.
    lag = roll_lag if roll_lag else 1.0
    a[LAG, ALPHA] = 1.0 / lag if roll_lag else 0.0
    a[LAG, LAG] = -1.0 / lag
    a[BOOM, BOOM_RATE] = 1.0
    gin = np.zeros((N_STATES, 3))
    gin[VC, 0] = gin[ALPHA_RATE, 1] = gin[BOOM_RATE, 2] = 1.0
    q = np.diag([spec.cargo_accel_psd, spec.roll_intensity, spec.boom_accel_psd])
    c = np.zeros((N_MEASUREMENTS, N_STATES))
    c[Y_BOOM, BOOM] = 1.0
    c[Y_CABLE, XC] = 1.0 / l
    c[Y_CABLE, ALPHA] = -t_a / l - 1.0
    c[Y_CABLE, BOOM] = -t_b / l - 1.0
    c[Y_ROLL, LAG if roll_lag else ALPHA] = 1.0
    c0 = np.array([beta0, -beta0, 0.0])
    quantum = max(encoder_resolution or 0.0, NOISE_FLOOR * math.sqrt(12.0))
    v = np.diag([quantum**2 / 12.0, quantum**2 / 12.0, max(roll_noise or 0.0, NOISE_FLOOR) ** 2])
    e = np.zeros((N_ESTIMATE, N_STATES))
    e[0, XC], e[0, ALPHA], e[0, BOOM] = 1.0 / l, -t_a / l, -t_b / l
    e[1, VC], e[1, ALPHA_RATE], e[1, BOOM_RATE] = 1.0 / l, -t_a / l, -t_b / l
    e[2, ALPHA] = e[3, ALPHA_RATE] = 1.0
    ad, wd = van_loan(a, gin @ q @ gin.T, period)
    gains = periodic_gains(ad, wd, c, v, m)
    return ObserverDesign(ad, c, c0, gains, e, period, m, roll_period, beta0, a, gin, q, wd, v)


def experiment_observer(crane: Crane, spec: CableObserver, sensors: Sensors) -> ObserverDesign:
    """``design_observer`` on the scale experiment's sensors (``params.Sensors``): its loop,
    encoders and tilt sensor."""
    rate = sensors.tilt_sample_rate
    return design_observer(
        crane,
        spec,
        sensors.control_period,
        sensors.encoder_resolution,
        sensors.tilt_lag,
        sensors.tilt_noise,
        None if rate is None else 1.0 / rate,
    )


def observer_phase(new_reading, since, m):
    """The gain's phase at this loop: 0 with a new roll reading, else one more loop since the
    last (at most m - 1: the first loops, before any reading, use the last phase's gain)."""
    if new_reading:
        return 0.0
    return min(since + 1.0, m - 1.0)


def observer_update(z, y, gain, ad, c, c0, prior, out):
    """One step of the filter: the prior ad z of the stored estimate z (into ``prior``),
    corrected by the phase's ``gain`` (n x 3) with the innovation y - (c prior + c0); into
    ``out``. Plain loops: it runs on floats, AutoDiffXd (object arrays) and in numba."""
    n = ad.shape[0]
    ny = c.shape[0]
    for i in range(n):
        s = 0.0 * z[0]
        for j in range(n):
            s = s + ad[i, j] * z[j]
        prior[i] = s
    for i in range(n):
        out[i] = prior[i]
    for r in range(ny):
        pred = c0[r]
        for j in range(n):
            pred = pred + c[r, j] * prior[j]
        innovation = y[r] - pred
        for i in range(n):
            out[i] = out[i] + gain[i, r] * innovation
    return out


def observer_estimate(z, e):
    """(theta, theta', alpha, alpha') of the stored estimate ``z``: ``e z``."""
    n = e.shape[1]
    th = thd = al = ald = 0.0 * z[0]
    for j in range(n):
        th = th + e[0, j] * z[j]
        thd = thd + e[1, j] * z[j]
        al = al + e[2, j] * z[j]
        ald = ald + e[3, j] * z[j]
    return th, thd, al, ald


@TemplateSystem.define("CableAngleObserver_", T_list=SCALARS)
def CableAngleObserver_(T):
    class Impl(LeafSystem_[T]):
        """The cable-angle observer (module docstring) as the experiment's computer runs it,
        every ``design.period``.

        Inputs ``boom_measured`` and ``cable_measured`` (the encoders' [reading, rate, 0]; the
        tip encoder's reading is theta - alpha - beta), ``roll_measured`` (the roll sensor's
        [reading, ...]) and, for a sampled roll sensor (``design.roll_period``),
        ``roll_readings`` (how many readings it has taken: a new one is corrected with the
        roll's gain). Outputs ``cable`` [theta, theta', 0] and ``roll`` [alpha, alpha', 0]:
        the estimate corrected with the readings the inputs hold now (direct feedthrough of
        held readings, so the law sees the estimate when the raw rebuild would give its
        value). Discrete state: the estimate of the previous readings (7), the roll readings
        seen, the loops since the last (the gain's phase); each loop stores the outputs'
        estimate.
        """

        def _construct(self, design: ObserverDesign, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.design = design
            self.boom_input = self.DeclareVectorInputPort("boom_measured", 3)
            self.cable_input = self.DeclareVectorInputPort("cable_measured", 3)
            self.roll_input = self.DeclareVectorInputPort("roll_measured", 3)
            self.readings_input = None
            if design.roll_period is not None:
                self.readings_input = self.DeclareVectorInputPort("roll_readings", 1)
            self.DeclareDiscreteState(N_STATES + 2)
            self.DeclarePeriodicDiscreteUpdateEvent(design.period, 0.0, self.Update)
            self.cable_output = self.DeclareVectorOutputPort("cable", 3, self.CalcCable)
            self.roll_output = self.DeclareVectorOutputPort("roll", 3, self.CalcRoll)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.design, converter=converter)

        def set_initial(self, context, theta0: float = 0.0, beta: float | None = None):
            """The first loop's prior: the level ship, the cable at ``theta0``, the boom at
            ``beta`` (``ObserverDesign.initial_state``), no roll reading seen."""
            d = self.design
            context.SetDiscreteState(np.append(d.initial_state(theta0, beta), [0.0, d.m - 1]))

        def corrected(self, context):
            """(estimate z, readings seen, phase): one ``observer_update`` of the stored
            estimate with the held readings."""
            d = self.design
            x = context.get_discrete_state_vector().CopyToVector()
            z = x[:N_STATES]
            seen, since = float(_value(x[N_STATES])), float(_value(x[N_STATES + 1]))
            if self.readings_input is None:
                count = seen + 1.0
            else:
                count = float(_value(self.readings_input.Eval(context)[0]))
            since = observer_phase(count > seen, since, d.m)
            y = [
                self.boom_input.Eval(context)[0],
                self.cable_input.Eval(context)[0],
                self.roll_input.Eval(context)[0],
            ]
            out = [0.0 * z[0]] * N_STATES
            prior = [0.0 * z[0]] * N_STATES
            observer_update(z, y, d.gains[int(since)], d.ad, d.c, d.c0, prior, out)
            return out, count, since

        def Update(self, context, discrete_state):
            out, count, since = self.corrected(context)
            zero = 0.0 * out[0]
            discrete_state.get_mutable_vector().SetFromVector(
                np.array([*out, zero + count, zero + since])
            )

        def CalcCable(self, context, output):
            th, thd, _, _ = observer_estimate(self.corrected(context)[0], self.design.e)
            output.SetFromVector(np.array([th, thd, 0.0 * th]))

        def CalcRoll(self, context, output):
            _, _, al, ald = observer_estimate(self.corrected(context)[0], self.design.e)
            output.SetFromVector(np.array([al, ald, 0.0 * al]))

    return Impl


CableAngleObserver = CableAngleObserver_[None]
