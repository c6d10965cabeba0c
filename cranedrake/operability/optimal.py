"""The yardstick: how much any luff controller could do with this drive.

The planar crane's linear model (``seas.linear``): the cargo's in-plane swing is the pendulum's
response to the tip's horizontal motion, theta = P(s) x_tip with P = -(s^2 + 2 mu s) / (l (s^2
+ 2 mu s + w0^2)); the tip moves with the ship, d = s - H alpha (the crane-plane sway and roll
at the crane, the boom fixed), and with the boom, c, at the luff rate beta' = g c' (g = eq
5.14's rate per unit tip rate at the nominal pose, ``kinematics.luff_for_tip_x``).

A controller that knew the whole sea in advance (not causal: no real controller can do
better) minimising E[theta^2] + r E[beta'^2] chooses, at each frequency,

    c = -|P|^2 d / (|P|^2 + r g^2 w^2),

leaving the swing power |P|^2 |d|^2 (r g^2 w^2 / (|P|^2 + r g^2 w^2))^2 and the rate power
g^2 w^2 |P|^4 |d|^2 / (|P|^2 + r g^2 w^2)^2 (the Wiener solution, frequency by frequency).
Sweeping the price r traces the least swing any luff controller can reach at each significant
luff rate: the front of ``front``. Its limiting Hs (``limiting_hs``: the best over r, each
judged on the study's statistics, ``design.linear_limiting_hs``) and its operability
(``operability_bound``) bound what every law of this project, the thesis's, the inertial one,
the designed schedule, an LQG or an MPC, can reach with the drive's rate. The heave's
parametric forcing and the out-of-plane swing are left out (the planar model's): for the 3-D
crane it is a bound on the in-plane part.

The causal optimum (the LQG / H2 yardstick, ``causal_front``): the best a controller can do
that knows the ship's motion up to now, exactly (an MRU without errors; the cable angle adds
nothing then, the model being exact), with the sea's spectrum as its shaping filter. Writing
the disturbance d = D e with e white and D its minimum-phase spectral factor (|D|^2 = S_d),
the tip's motion by the boom c = Y e, and Psi = |P|^2 + r g^2 w^2 = M M* (M minimum phase),
the cost E[theta^2] + r E[beta'^2] = int Psi |Y|^2 + 2 Re(|P|^2 D conj(Y)) + |P|^2 |D|^2 is
least over causal Y at (M in closed form, ``rate_factor``)

    Y = -{ |P|^2 D / M* }_+ / M                         (Wiener-Hopf; {.}_+ the causal part)

(Kailath, Sayed and Hassibi, *Linear Estimation*, 2000, ch 7; the state-space LQR with the
shaping filter's states known gives the same, ``tests/test_inertial_law.py`` checks it against
``scipy.linalg``'s Riccati solution). D comes from the cepstrum (the log-spectrum's
causal half) on the unit circle, which the bilinear map w = w0 tan(theta / 2) lays over the
whole frequency axis (``causal_grid``: a uniform grid in w would cut the spectrum's tail and
put the phase out by a part in W / w);
the causal front lies between the non-causal one and the uncontrolled crane.
"""

from __future__ import annotations

import numpy as np

from cranedrake.metrics import significant_from_variance
from cranedrake.operability.design import linear_limiting_hs, spectral_inputs
from cranedrake.operability.evaluation import _percent
from cranedrake.operability.study import OperabilityStudy
from cranedrake.params import require
from cranedrake.physics.kinematics import luff_for_tip_x
from cranedrake.seas import linear

__all__ = [
    "PRICES",
    "causal_front",
    "causal_powers",
    "front",
    "limiting_hs",
    "operability_bound",
]

#: The prices r searched [rad^2 / (rad/s)^2], log-spaced: from rate nearly free to nearly
#: forbidden.
PRICES = tuple(np.geomspace(1e-4, 1e4, 81))


def _rate_gain(crane) -> float:
    """g: the luff rate per unit horizontal tip rate at the nominal pose (eq 5.14)."""
    b = crane.boom
    return float(
        luff_for_tip_x(
            (b.nominal_tip_x, 1.0, 0.0), (0.0, 0.0, 0.0), b.pivot_distance, b.pivot_angle, b.length
        )[1]
    )


def _disturbance_power(x, height: float) -> np.ndarray:
    """|d|^2 per unit S(w) on the spectral inputs ``x``: the fixed boom's tip motion d = s -
    H alpha (``seas.linear``'s sway-roll power), over the directions."""
    return linear._sway_roll_power(x, lambda we: (np.ones_like(we), -height * np.ones_like(we)))


def _powers(x, crane, prices) -> tuple:
    """(swing, rate) power per unit S(w) for each price (points, prices) on the spectral
    inputs ``x``: the tip's disturbance d = s - H alpha through the Wiener optimum (module
    docstring), over the directions (their weighted sum of |d|^2)."""
    height, g = crane.boom.nominal_tip_height, _rate_gain(crane)
    if x.collapsed is None:  # at speed the directions meet the waves at their own frequencies
        raise ValueError("the optimal bound needs a ship at rest (one encounter frequency)")
    w = x.encounter[0]
    dd = _disturbance_power(x, height)
    p2 = np.abs(linear.pendulum_transfer(w, crane.cargo)) ** 2
    r = np.asarray(prices, dtype=float)[None, :]
    q = r * (g * w[:, None]) ** 2
    denom = p2[:, None] + q
    with np.errstate(invalid="ignore", divide="ignore"):
        swing = np.where(denom > 0, p2[:, None] * dd[:, None] * (q / denom) ** 2, 0.0)
        rate = np.where(
            denom > 0, (g * w[:, None]) ** 2 * p2[:, None] ** 2 * dd[:, None] / denom**2, 0.0
        )
    return swing, rate


#: The causal optimum's grid: CAUSAL_POINTS on the unit circle, mapped onto the whole
#: frequency axis by the bilinear transform w = (2 / T) tan(theta / 2) with 2 / T the
#: pendulum's w0 (the grid is finest there: w0 2 pi / CAUSAL_POINTS = 1.2e-4 rad/s at the
#: T-ACS's 89 ft hoist, against the resonance's width 2 mu = 2e-3 1/s); the floor of a
#: spectrum below its peak (its log stays finite where the sea has no power).
CAUSAL_POINTS, SPECTRAL_FLOOR = 2**15, 1e-12


def causal_grid(w0: float) -> tuple:
    """(w, dw/dtheta) on the bilinear grid (the FFT's order of theta in [-pi, pi)); theta = -pi
    (w = -infinity) is given a finite, huge w."""
    theta = 2.0 * np.pi * np.fft.fftfreq(CAUSAL_POINTS)
    w = w0 * np.tan(theta / 2.0)
    w[CAUSAL_POINTS // 2] = -1e12 * w0
    return w, w0 * (1.0 + (w / w0) ** 2) / 2.0


def _minimum_phase(power: np.ndarray) -> np.ndarray:
    """The minimum-phase factor F of a spectrum on the bilinear grid (|F|^2 = power): the
    exponential of the causal half of its log's cepstrum (numpy's FFT convention, e^{-i w t}:
    a causal sequence has its samples at n >= 0; the bilinear map keeps minimum phase)."""
    n = power.size
    floor = SPECTRAL_FLOOR * max(float(np.max(power)), 1e-300)
    cep = np.fft.ifft(np.log(np.maximum(power, floor))).real
    fold = np.zeros(n)
    fold[0] = 0.5
    fold[1 : n // 2] = 1.0
    fold[n // 2] = 0.5
    return np.exp(np.fft.fft(cep * fold))


def _causal_part(spectrum: np.ndarray) -> np.ndarray:
    """{X}_+ of a strictly proper X on the bilinear grid: the transform of its sequence's
    n >= 1 half, plus the n = 0 sample that makes it vanish at w = infinity (theta = pi), as
    the continuous causal part of a strictly proper function does."""
    h = np.fft.ifft(spectrum)
    n = spectrum.size
    h[n // 2 :] = 0.0
    signs = np.where(np.arange(n // 2) % 2 == 0, 1.0, -1.0)
    h[0] = -np.sum(h[1 : n // 2] * signs[1:])
    return np.fft.fft(h)


def rate_factor(w, cargo, g: float, r: float):
    """M(iw), the minimum-phase factor of Psi = |P|^2 + r g^2 w^2 (module docstring), in
    closed form: with Delta(s) = s^2 + 2 mu s + w0^2 (eq 5.6 at k = 0) and P = -s (s + 2 mu) /
    (l Delta), Psi l^2 Delta(s) Delta(-s) = -s^2 m(s), m(s) = (s^2 - 4 mu^2) - r g^2 l^2
    Delta(s) Delta(-s) an even quartic with no root on the imaginary axis; R(s) the monic
    product over its two left-half-plane roots gives M(s) = sqrt(r) g s R(s) / Delta(s)."""
    l, mu, w0 = cargo.cable_length, cargo.damping, cargo.natural_frequency
    a = r * g**2 * l**2
    # m(s) as a quadratic in u = s^2: -a u^2 + (1 - a (2 w0^2 - 4 mu^2)) u - (4 mu^2 + a w0^4)
    u = np.roots([-a, 1.0 - a * (2.0 * w0**2 - 4.0 * mu**2), -(4.0 * mu**2 + a * w0**4)])
    roots = [
        -np.sqrt(complex(x)) if np.sqrt(complex(x)).real > 0 else np.sqrt(complex(x)) for x in u
    ]
    s = 1j * np.asarray(w, dtype=float)
    big_r = (s - roots[0]) * (s - roots[1])
    delta = s * s + 2.0 * mu * s + w0**2
    return np.sqrt(r) * g * s * big_r / delta, big_r, delta


def causal_powers(disturbance, cargo, g: float, prices) -> tuple:
    """(swing variance, rate variance), each (prices,), of the causal optimum (module
    docstring) for a tip disturbance of one-sided spectrum ``disturbance`` [m^2 s] on the
    bilinear grid (``causal_grid`` of the cargo's w0; even in w), the pendulum of
    ``cargo`` (``seas.linear.pendulum_transfer``) and the luff rate per tip rate ``g``.
    M's zero at w = 0, where P has one too, is divided out: P / M and w / M are regular."""
    w, jacobian = causal_grid(cargo.natural_frequency)
    step = 2.0 * np.pi / w.size * jacobian  # dw at each point
    step[w.size // 2] = 0.0  # w = infinity: no power
    d = _minimum_phase(np.asarray(disturbance, dtype=float))
    p = linear.pendulum_transfer(w, cargo)
    s = 1j * w
    swing, rate = [], []
    for r in np.asarray(prices, dtype=float):
        m, big_r, delta = rate_factor(w, cargo, g, r)
        # P / M = -(s + 2 mu) / (l sqrt(r) g R): P's factor s cancels M's
        p_over_m = -(s + 2.0 * cargo.damping) / (cargo.cable_length * np.sqrt(r) * g * big_r)
        plus = _causal_part(p * d * np.conj(p_over_m))  # {|P|^2 D / M*}_+
        swing.append(0.5 * np.sum(step * np.abs(p * d - p_over_m * plus) ** 2))
        # g w Y = -{.}_+ g w / M, and g w / M = -i Delta / (sqrt(r) R)
        rate.append(0.5 * np.sum(step * np.abs(plus * delta / (np.sqrt(r) * big_r)) ** 2))
    return np.array(swing), np.array(rate)


def causal_front(study: OperabilityStudy, points: int = 4000, prices=PRICES, inputs=None) -> tuple:
    """(swing, rate), each (prices, J, I): ``front`` for the causal optimum (module docstring):
    the significant in-plane swing [rad] and luff rate [rad/s] per metre of Hs of the best
    causal controller at each price, at each (heading, Tp) of the study."""
    crane = study.crane
    require(
        crane.cargo.damping > 0,
        "cargo damping",
        "> 0 1/s for the causal optimum (an undamped pendulum's poles lie on its frequency "
        "grid's axis)",
        crane.cargo.damping,
        "damping",
    )
    height, g = crane.boom.nominal_tip_height, _rate_gain(crane)
    w, _ = causal_grid(crane.cargo.natural_frequency)
    inputs = spectral_inputs(study, points) if inputs is None else inputs
    shape = (len(prices), len(study.grid.headings), len(study.grid.tp))
    swing, rate = np.zeros(shape), np.zeros(shape)
    for j, seas in enumerate(inputs):
        for i, x in enumerate(seas):
            if x.collapsed is None:
                raise ValueError("the optimal bound needs a ship at rest (one encounter frequency)")
            power = _disturbance_power(x, height)
            sd = np.interp(np.abs(w), x.encounter[0], power * x.density, left=0.0, right=0.0)
            var_swing, var_rate = causal_powers(sd, crane.cargo, g, prices)
            swing[:, j, i] = significant_from_variance(var_swing)
            rate[:, j, i] = significant_from_variance(var_rate)
    return swing, rate


def front(study: OperabilityStudy, points: int = 4000, prices=PRICES, inputs=None) -> tuple:
    """(swing, rate), each (prices, J, I): the significant in-plane swing [rad] and luff rate
    [rad/s] per metre of Hs of the optimum at each price, at each (heading, Tp) of the study.
    ``inputs``: ``design.spectral_inputs(study, points)`` if already made (``causal_front``
    takes the same)."""
    inputs = spectral_inputs(study, points) if inputs is None else inputs
    shape = (len(prices), len(study.grid.headings), len(study.grid.tp))
    swing, rate = np.zeros(shape), np.zeros(shape)
    for j, seas in enumerate(inputs):
        both = linear._over_seas(
            seas, lambda x: np.concatenate(_powers(x, study.crane, prices), axis=1)
        )  # (I, 2 prices)
        swing[:, j] = both[:, : len(prices)].T
        rate[:, j] = both[:, len(prices) :].T
    return swing, rate


def limiting_hs(study: OperabilityStudy, threshold: float, fronts=None) -> np.ndarray:
    """(J, I): the largest Hs at which some price's optimum meets the swing limit
    ``threshold`` [rad] and the drive's luff rate (``design.linear_limiting_hs``, the study's
    statistics: extremes over the exposure where the study judges them), capped at the grid's
    largest Hs."""
    swing, rate = front(study) if fronts is None else fronts
    lim = linear_limiting_hs(study, swing, rate, threshold)
    return np.minimum(np.max(lim, axis=0), study.grid.hs[-1])


def operability_bound(study: OperabilityStudy, fronts=None) -> np.ndarray:
    """(T,): the percent operability over the study's sea-state table, every heading weighted
    as the evaluation weighs it, of the optimum at each of the study's swing limits: no luff
    controller with this drive can do better (module docstring)."""
    fronts = front(study) if fronts is None else fronts
    g = study.grid
    lim = np.stack([limiting_hs(study, t, fronts) for t in study.criteria.significant_swing])
    percent = _percent(study.sea_table, g.tp, lim[:, None])[:, 0]  # (T, J)
    return percent @ g.heading_weights
