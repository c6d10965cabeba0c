"""The frequency-domain companion: the linear cable swing of the planar crane driven by the
ship's motion, for screening sea states before the nonlinear runs.

Linearized, eq 5.3 with the boom tip's horizontal motion x_p(t) is

    theta'' + 2 mu theta' + w0^2 theta = -(x_p'' + 2 mu x_p') / l.

* Uncontrolled (boom fixed at beta_0): the tip moves with the ship, x_p = s - H alpha to first
  order, with s the sway, alpha the roll and H = d sin(phi) + L sin(beta_0) the tip's height
  above the centre of gravity (eq 5.12 linearized). So Theta = -(s^2 + 2 mu s) X_p /
  (l (s^2 + 2 mu s + w0^2)).
* Controlled (eq 5.4 through eq 5.14, boom ideal): the law holds the tip at x_0 + k l
  sin(theta(t - tau)) in inertial x relative to the pivot's line, so the roll cancels and only
  the sway reaches the tip: x_p = s + k l theta(t - tau), and Theta = -(s^2 + 2 mu s) S /
  (l Delta(s)) with Delta(s) = (s^2 + 2 mu s)(1 + k e^{-s tau}) + w0^2, the characteristic
  function of eq 5.6. The sampled delay line lags by tau + h/2 on average, which is used.
* With the ship's motion measured (``DelayedFeedback.cancellation`` w, ``cancel_translation``,
  an MRU of transfer M): x_p = (1 - w M_s) s - H (1 - w M_a) alpha + k l theta(t - tau)
  (``residual_motion``; the thesis's law is w = 1, M_a = 1, M_s = 0).

Heave enters only parametrically (second order) and is left out. For a motion given as a sum
of sinusoids (``MotionComponents``) each component passes through H(i w_e) (signed
frequencies are fine: H(-i w) is the conjugate of H(i w)), and the swing's variance is the sum
of |theta_i|^2 / 2: the significant amplitude is twice its square root.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from cranedrake.metrics import significant_from_variance
from cranedrake.params import Crane, DelayedFeedback
from cranedrake.params.mru import ANGLE, TRANSLATION, mru_transfer
from cranedrake.physics.kinematics import luff_for_tip_x
from cranedrake.seas.rao import DOFS, at_point
from cranedrake.seas.ship_motion import STARBOARD, MotionComponents, to_crane_plane
from cranedrake.seas.spectra import spreading
from cranedrake.seas.waves import encounter_frequency
from cranedrake.stability.delay_equation import characteristic


def pendulum_transfer(omega, cargo, feedback: DelayedFeedback | None = None):
    """The cable angle per metre of horizontal motion X of the point the loop holds the tip
    to [rad/m], -(s^2 + 2 mu s) / (l Delta(s)) at s = i omega (module docstring): uncontrolled
    X is the tip's own motion and Delta = s^2 + 2 mu s + w0^2; under the law (gain k, the
    sampled delay's mean lag tau + h/2) X is the law's centre's and Delta is eq 5.6's."""
    s = 1j * np.asarray(omega, dtype=float)
    p = s * s + 2 * cargo.damping * s
    k, lag = (0.0, 0.0) if feedback is None else (feedback.gain, _lag(feedback))
    delta = characteristic(s, k, lag, cargo.natural_frequency, cargo.damping)
    return -p / (cargo.cable_length * delta)


def _lag(feedback: DelayedFeedback) -> float:
    """The sampled delay line's mean lag, tau + h/2."""
    return feedback.delay + feedback.sample_period / 2


def residual_motion(omega, feedback: DelayedFeedback | None, mru=None):
    """(R_sway, R_roll): the part of the ship's sway and roll that the law leaves on the tip,
    1 - w M(i w) for a motion the law cancels with weight w = ``feedback.cancellation``
    through the sensor transfer M (``params.mru.mru_transfer``; 1 for exact sensors), 1 for a
    motion it does not read (the sway, unless ``cancel_translation``) and for the
    uncontrolled crane: eq 5.13 with the measured motion, linearised
    (``kinematics.feedback_boom_reference``)."""
    one = np.ones(np.shape(omega), dtype=complex)
    if feedback is None:
        return one, one
    w = feedback.cancellation
    m_roll = mru_transfer(omega, ANGLE, mru)
    m_sway = mru_transfer(omega, TRANSLATION, mru) if feedback.cancel_translation else 0.0 * one
    return one - w * m_sway, one - w * m_roll


def swing_transfer(omega, crane: Crane, feedback: DelayedFeedback | None = None, mru=None):
    """(H_sway, H_roll): the cable angle per unit sway [rad/m] and per unit roll [rad/rad] at
    the frequencies ``omega`` (module docstring): the pendulum's response to what the law
    leaves of each motion on the tip (``residual_motion``; the roll moves the tip by -H alpha,
    H the tip's height above the roll centre), the ship's motion read through ``mru``."""
    h = pendulum_transfer(omega, crane.cargo, feedback)
    r_sway, r_roll = residual_motion(omega, feedback, mru)
    return h * r_sway, -crane.boom.nominal_tip_height * h * r_roll


def linear_swing(
    motion: MotionComponents, crane: Crane, feedback: DelayedFeedback | None = None, mru=None
) -> np.ndarray:
    """The complex swing amplitude of each component (its theta is Re{a e^{i w_e t}})."""
    h_sway, h_roll = swing_transfer(motion.omega, crane, feedback, mru)
    return h_sway * motion.c[DOFS.index("sway")] + h_roll * motion.c[DOFS.index("roll")]


def significant_swing(
    motion: MotionComponents, crane: Crane, feedback: DelayedFeedback | None = None, mru=None
) -> float:
    """The linear estimate of the significant swing (2 sigma) [rad]."""
    theta = linear_swing(motion, crane, feedback, mru)
    return float(significant_from_variance(0.5 * np.sum(np.abs(theta) ** 2)))


@dataclass(frozen=True)
class SpectralInputs:
    """What the spectral estimate needs of the sea and the ship, apart from the crane's loop:
    the frequency grid ``w`` [rad/s], per direction its weight, encounter frequencies and the
    crane-plane sway and roll RAOs at the crane's station, and S(w) (``spectral_inputs``)."""

    w: np.ndarray
    weights: np.ndarray  # (directions,)
    encounter: np.ndarray  # (directions, points)
    sway: np.ndarray  # (directions, points)
    roll: np.ndarray
    density: np.ndarray  # (points,)
    # With one encounter frequency for every direction (no speed), the directions' weighted
    # sums sum D |R_sway|^2, sum D |R_roll|^2 and sum D R_sway conj(R_roll) (points,): the
    # integral over directions collapses onto them, exactly
    collapsed: tuple | None = None
    # With ``all_dofs``: every motion's RAO in the crane's plane (directions, 6, points) or,
    # collapsed, their weighted cross products sum D R_a conj(R_b) (points, 6, 6)
    motion: np.ndarray | None = None
    motion_cross: np.ndarray | None = None


def spectral_inputs(
    sea,
    table,
    crane_position,
    speed: float = 0.0,
    points: int = 40_000,
    directions: int = 181,
    slew: float = STARBOARD,
    omega=None,
    all_dofs: bool = False,
) -> SpectralInputs:
    """The sea's and ship's part of ``significant_swing_spectral`` (reused over controllers),
    on ``points`` frequencies over the sea's band or on the frequencies ``omega`` (a grid
    shared by several seas of one heading: ``with_sea`` then gives each its density);
    ``all_dofs`` keeps every motion's RAO too (``significants_from_transfer``)."""
    if omega is None:
        lo, hi = sea.frequency_band()
        w = np.linspace(lo, hi, points)
    else:
        w = np.asarray(omega, dtype=float)
    if sea.spreading is None:
        heads, weights = np.array([sea.heading]), np.array([1.0])
    else:
        rel = np.linspace(-np.pi, np.pi, directions)
        weights = spreading(rel, sea.spreading) * (rel[1] - rel[0])
        heads = sea.heading + rel
    station = (crane_position[0], 0.0, 0.0)
    sway, roll, enc, motion = [], [], [], []
    # At zero speed every direction meets the waves at their own frequency: the motions' cross
    # products collapse over the directions as they are made (no directions' RAOs kept).
    motion_cross = np.zeros((w.size, 6, 6), dtype=complex) if all_dofs and speed == 0 else None
    for weight, head in zip(weights, heads, strict=True):
        rao = to_crane_plane(at_point(table.at(w, np.full_like(w, head)), station), slew)
        sway.append(rao[DOFS.index("sway")])
        roll.append(rao[DOFS.index("roll")])
        enc.append(encounter_frequency(w, head, speed))
        if motion_cross is not None:
            r = np.asarray(rao)
            motion_cross += weight * np.einsum("ap,bp->pab", r, np.conj(r))
        elif all_dofs:
            motion.append(np.asarray(rao))
    sway, roll, enc = np.array(sway), np.array(roll), np.array(enc)
    collapsed = None
    motion = np.array(motion) if all_dofs and motion_cross is None else None
    if np.all(enc == enc[0]):
        d = weights[:, None]
        collapsed = (
            np.sum(d * np.abs(sway) ** 2, axis=0),
            np.sum(d * np.abs(roll) ** 2, axis=0),
            np.sum(d * sway * np.conj(roll), axis=0),
        )
    return SpectralInputs(
        motion=motion,
        motion_cross=motion_cross,
        w=w,
        weights=weights,
        encounter=enc,
        sway=sway,
        roll=roll,
        density=sea.density(w),
        collapsed=collapsed,
    )


def with_sea(inputs: SpectralInputs, sea) -> SpectralInputs:
    """``inputs`` for another sea of the same heading and spreading: its density on the same
    frequencies (the RAOs and directions are the sea's heading's, not its period's)."""
    return replace(inputs, density=sea.density(inputs.w))


def _sway_roll_power(inputs: SpectralInputs, transfer) -> np.ndarray:
    """(points,): the power per unit S(w) of a response to the crane plane's sway and roll,
    ``transfer(w_e)`` giving its (H_sway, H_roll); collapsed over the directions onto
    |H_s|^2 S_ss + |H_r|^2 S_rr + 2 Re(H_s conj(H_r) S_sr), else summed over them."""
    if inputs.collapsed is not None:
        ss, rr, sr = inputs.collapsed
        h_sway, h_roll = transfer(inputs.encounter[0])
        return (
            np.abs(h_sway) ** 2 * ss
            + np.abs(h_roll) ** 2 * rr
            + 2.0 * np.real(h_sway * np.conj(h_roll) * sr)
        )
    power = 0.0
    for i, weight in enumerate(inputs.weights):
        h_sway, h_roll = transfer(inputs.encounter[i])
        power = power + weight * np.abs(h_sway * inputs.sway[i] + h_roll * inputs.roll[i]) ** 2
    return power


def _motion_power(inputs: SpectralInputs, transfer) -> np.ndarray:
    """(points, r): the power per unit S(w) of r responses to every motion of the crane,
    ``transfer(w_e)`` giving (points, r, 6) (``significants_from_transfer``)."""
    if inputs.motion_cross is not None:
        t = transfer(inputs.encounter[0])  # (points, r, 6)
        return np.einsum("pra,pab,prb->pr", t, inputs.motion_cross, np.conj(t)).real
    if inputs.motion is None:
        raise ValueError("significants_from_transfer: spectral inputs made with all_dofs")
    power = 0.0
    for i, weight in enumerate(inputs.weights):
        r = np.einsum("pra,ap->pr", transfer(inputs.encounter[i]), inputs.motion[i])
        power = power + weight * np.abs(r) ** 2
    return power


def _over_seas(seas: list, power) -> np.ndarray:
    """The significant amplitude (2 sigma) of a response in each of ``seas`` (inputs),
    ``power(inputs)`` its power per unit S(w) (points, ...): for seas that differ only in
    their density (``with_sea`` of one heading) the power is computed once and integrated
    against each density."""
    first = seas[0]
    shared = all(
        x.w is first.w
        and x.encounter is first.encounter
        and x.sway is first.sway
        and x.roll is first.roll
        and x.collapsed is first.collapsed
        and x.motion is first.motion
        and x.motion_cross is first.motion_cross
        for x in seas
    )
    if shared:
        p = power(first)
        density = np.stack([x.density for x in seas]).reshape((len(seas), -1) + (1,) * (p.ndim - 1))
        variance = np.trapezoid(p[None] * density, first.w, axis=1)
    else:
        variance = []
        for x in seas:
            p = power(x)
            variance.append(
                np.trapezoid(p * x.density.reshape((-1,) + (1,) * (p.ndim - 1)), x.w, axis=0)
            )
        variance = np.array(variance)
    return significant_from_variance(variance)


def significant_over_seas(seas: list, transfer) -> np.ndarray:
    """``significant_from_inputs``'s estimate in each of ``seas`` (inputs) of a response to
    the crane plane's sway and roll, ``transfer(w_e)`` giving its (H_sway, H_roll); a
    heading's seas share one power (``_over_seas``)."""
    return _over_seas(seas, lambda x: _sway_roll_power(x, transfer))


def _spectral_significant(inputs: SpectralInputs, transfer) -> float:
    return float(significant_over_seas([inputs], transfer)[0])


def significant_from_inputs(
    inputs: SpectralInputs, crane: Crane, feedback: DelayedFeedback | None = None, mru=None
) -> float:
    """2 sqrt(int int |H_sway R_sway + H_roll R_roll|^2 S(w) D(b) dw db) on ``inputs``."""
    return _spectral_significant(inputs, lambda w: swing_transfer(w, crane, feedback, mru))


def significants_from_transfer(seas: list, transfer) -> np.ndarray:
    """(seas, r): the significant amplitude (2 sigma) of each of r responses to every motion of
    the crane, in each of ``seas`` (inputs made with ``all_dofs``): ``transfer(w_e)`` gives
    (points, r, 6), each response per unit of each motion (``seas.rao.DOFS`` order, the
    crane's plane) at the encounter frequencies; 2 sqrt(int int |sum_a T_a R_a|^2 S(w) D(b)
    dw db). The seas of one heading (``with_sea``) share the power, computed once."""
    return _over_seas(seas, lambda x: _motion_power(x, transfer))


def sensor_error_significant(
    crane: Crane, feedback: DelayedFeedback | None, mru, points: int = 4000
) -> float:
    """The significant swing [rad] that the MRU's reading errors alone drive under the law:
    the law cancels w times the measured motion, so an error e_a on the roll and e_s on the
    sway move the boom's reference as a tip motion w (H e_a - e_s)
    (``feedback_boom_reference``'s linearisation; e_s only where the law cancels the sway). The
    errors are in the readings' values, not in their rates, so the boom's PID follows them
    through (kp s + ki) / (J s^3 + kd s^2 + kp s + ki) (J the boom's effective inertia; the
    cargo's coupling left out), then the closed loop's ``pendulum_transfer``. Each
    error is the MRU's sampled first-order Gauss-Markov sequence (``params.mru.reading_error``:
    standard deviation sigma, memory a, period h), of one-sided density sigma^2 h / pi (1 -
    a^2) / |1 - a e^(-i w h)|^2 on [0, pi / h]. Zero without an MRU or a law; independent of
    the sea (it adds to the sea's variance)."""
    if mru is None or feedback is None or feedback.cancellation == 0.0:
        return 0.0
    h, a = mru.output_period, mru.noise_memory
    w0 = crane.cargo.natural_frequency
    # the pendulum's band holds all of it: a log grid up to Nyquist, fine at the resonance
    omega = np.unique(
        np.concatenate(
            [
                np.geomspace(1e-4 * w0, math.pi / h, points),
                w0 * np.linspace(0.8, 1.2, points),
            ]
        )
    )
    shape = (1.0 - a * a) / np.abs(1.0 - a * np.exp(-1j * omega * h)) ** 2 * h / math.pi
    height = crane.boom.nominal_tip_height
    tip = (height * mru.angle_noise) ** 2
    if feedback.cancel_translation:
        tip = tip + mru.translation_noise**2
    g = crane.pid
    sw = 1j * omega
    servo = (g.kp * sw + g.ki) / (
        crane.effective_boom_inertia * sw**3 + g.kd * sw**2 + g.kp * sw + g.ki
    )
    gain = np.abs(servo * pendulum_transfer(omega, crane.cargo, feedback)) ** 2
    variance = feedback.cancellation**2 * tip * np.trapezoid(gain * shape, omega)
    return float(significant_from_variance(variance))


def boom_rate_transfer(omega, crane: Crane, feedback: DelayedFeedback | None = None, mru=None):
    """(B_sway, B_roll): the luff rate beta' per unit sway [rad/s per m] and per unit roll
    [rad/s per rad] at ``omega``, the boom ideal. Eq 5.14's rate is linear in the rates of its
    inputs, beta' = g_x (x_p' - w s_m') + g_a w alpha_m' at the nominal pose (the law's view
    of the ship, ``kinematics.cancelling_luff``), so ``luff_for_tip_x`` itself gives g_x and
    g_a; x_p' = i w k l e^{-i w tau} theta (eq 5.4 through the delay line, which carries
    theta'), theta the swing of ``swing_transfer``, and s_m, alpha_m the motions as measured
    (``mru``). Uncontrolled, the boom is fixed: zero."""
    s = 1j * np.asarray(omega, dtype=float)
    if feedback is None:
        return np.zeros_like(s), np.zeros_like(s)
    b = crane.boom
    x0 = b.nominal_tip_x

    def rate(xd, ad):
        return luff_for_tip_x(
            (x0, xd, 0.0), (0.0, ad, 0.0), b.pivot_distance, b.pivot_angle, b.length
        )[1]

    g_x, g_a = rate(1.0, 0.0), rate(0.0, 1.0)
    h_sway, h_roll = swing_transfer(omega, crane, feedback, mru)
    r_sway, r_roll = residual_motion(omega, feedback, mru)
    feedback_rate = g_x * feedback.gain * crane.cargo.cable_length * s * np.exp(-s * _lag(feedback))
    # the cancelled part of each motion, w M = 1 - R
    return (
        feedback_rate * h_sway - g_x * (1.0 - r_sway) * s,
        feedback_rate * h_roll + g_a * (1.0 - r_roll) * s,
    )


def boom_rate_from_inputs(
    inputs: SpectralInputs, crane: Crane, feedback: DelayedFeedback | None = None, mru=None
) -> float:
    """The linear significant luff rate (2 sigma of beta') on ``inputs`` [rad/s]."""
    return _spectral_significant(inputs, lambda w: boom_rate_transfer(w, crane, feedback, mru))


def significant_swing_spectral(
    sea,
    table,
    crane_position,
    crane: Crane,
    feedback: DelayedFeedback | None = None,
    speed: float = 0.0,
    points: int = 40_000,
    directions: int = 181,
    slew: float = STARBOARD,
) -> float:
    """The linear significant swing from the spectrum itself, 2 sqrt(int int |H_sway R_sway +
    H_roll R_roll|^2 S(w) D(b) dw db), with the RAOs R at the crane's station in the crane's
    plane (slewed to ``slew``) and H at the encounter frequency. The frequency grid
    (``points``) resolves the pendulum's resonance however lightly damped, which a
    realisation's components cannot: a realisation's estimate scatters about this one from
    seed to seed. Stationary: the swing of a run long against 1 / mu."""
    return significant_from_inputs(
        spectral_inputs(sea, table, crane_position, speed, points, directions, slew),
        crane,
        feedback,
    )


#: Samples x components evaluated at once by ``linear_swing_history`` (16 MB of complex).
HISTORY_BLOCK = 1_000_000


def linear_swing_history(
    motion: MotionComponents,
    crane: Crane,
    t,
    feedback: DelayedFeedback | None = None,
    from_rest: bool = True,
    mru=None,
) -> np.ndarray:
    """theta(t) of the linear model for this very realisation (the nonlinear run's twin):
    the steady response Re sum_i a_i e^{i w_i t} (``linear_swing``) and, uncontrolled, the
    free oscillation that starts the pendulum at rest, theta(0) = theta'(0) = 0, as the
    nonlinear runs start: e^{-mu t} (A cos w_d t + B sin w_d t), A = -theta_p(0),
    B = (mu A - theta_p'(0)) / w_d, w_d = sqrt(w0^2 - mu^2). The controlled loop's own
    transient (a delay equation's, damped at the rate of eq 5.6's rightmost root) is left out:
    compare after it has died away. ``from_rest=False``: the steady response alone, the twin
    of a run started on it (``lanes.stationary``)."""
    t = np.asarray(t, dtype=float)
    a = linear_swing(motion, crane, feedback, mru)
    theta = np.empty(t.shape)
    block = max(1, HISTORY_BLOCK // max(1, motion.omega.size))  # bounded memory per block
    for start in range(0, t.size, block):
        e = np.exp(1j * np.multiply.outer(t.ravel()[start : start + block], motion.omega))
        theta.ravel()[start : start + block] = (e @ a).real
    if feedback is None and from_rest:
        c = crane.cargo
        mu, w0 = c.damping, c.natural_frequency
        wd = math.sqrt(w0 * w0 - mu * mu)
        big_a = -float(np.sum(a).real)
        big_b = (mu * big_a - float(np.sum(1j * motion.omega * a).real)) / wd
        theta = theta + np.exp(-mu * t) * (big_a * np.cos(wd * t) + big_b * np.sin(wd * t))
    return theta
