"""The lanes' stepping, written once for every lane kind (``planar``, ``crane3d``,
``experiment``): what each lane does between its physics calls, exactly as the Drake diagram
does it, so that each lane kind is only its state, its derivative function and its
statistics.

* **Ship motion by phasor recurrence** (``phasors``, ``advance``, ``commit``, ``dof``): each
  wave component's phasor e^{i w t} turns by e^{i w h / 2} per half step (RK3's stages sit at
  t, t + h/2, t + h), so the loop makes no sin calls; a degree of freedom's (value, rate,
  acceleration) is Re(c z), Re(i w c z), Re(-w^2 c z) summed over the components.
* **Drake's fixed-step integrators**: ``RungeKutta3Integrator`` (Kutta's third-order method:
  k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1), k3 = f(t + h, x - h k1 + 2 h k2),
  x <- x + h/6 (k1 + 4 k2 + k3); ``rk3_stage2``, ``rk3_stage3``, ``rk3_update``) and
  ``RungeKutta2Integrator`` (Heun's method, in Drake's own order of operations:
  ``rk2_predict``, ``rk2_correct``).
* **Drake's ``DiscreteTimeDelay``** of N samples as a ring of N + 1 (theta, theta', theta'')
  rows (``ring``, ``ring_read``, ``ring_write``; ``held_slot`` is the sample written at update
  k, ``delayed_slot`` the one released): the diagram's delay line holds N + 1 samples.
* **Drake's ``PidController``** (``pid``: u = kp e + kd e' + ki z, in Drake's order) and the
  saturated PID with back-calculation anti-windup of ``builders.crane3d`` (``saturate``:
  z' = e - K_b (u - sat(u))).
* **The strike check**: the crossing's time between two samples is
  ``physics.kinematics.crossing_time``, the diagram monitor's own function.

Every function here is plain arithmetic on floats, tuples and numpy arrays, registered with
numba (``register_jitable``) so that the compiled kernels inline it, and callable as it is
when the kernels run interpreted (the reference and the fallback).
"""

from __future__ import annotations

import inspect
import math

import numpy as np

try:  # numba compiles the kernels; without it the same kernels run interpreted
    import numba
    from numba.extending import register_jitable

    HAVE_NUMBA = True
    prange = numba.prange
except ImportError:  # pragma: no cover - exercised where numba is absent
    numba = None
    HAVE_NUMBA = False
    prange = range

from cranedrake.metrics import significant_from_sums
from cranedrake.params._checks import require

# -- the ship's motion --------------------------------------------------------------------


def phasors(omega, lane, h):
    """The lane's phasors at t = 0 and their turn over half a step, e^{i w h / 2}."""
    ncomp = omega.shape[1]
    z_re, z_im = np.ones(ncomp), np.zeros(ncomp)
    half_re, half_im = np.empty(ncomp), np.empty(ncomp)
    for i in range(ncomp):
        half_re[i] = math.cos(0.5 * h * omega[lane, i])
        half_im[i] = math.sin(0.5 * h * omega[lane, i])
    return z_re, z_im, half_re, half_im


def advance(z_re, z_im, half_re, half_im, zs_re, zs_im):
    """The phasors at t + h/2 (row 1 of zs) and t + h (row 2) from those at t."""
    for i in range(z_re.shape[0]):
        re = z_re[i] * half_re[i] - z_im[i] * half_im[i]
        im = z_re[i] * half_im[i] + z_im[i] * half_re[i]
        zs_re[1, i] = re
        zs_im[1, i] = im
        zs_re[2, i] = re * half_re[i] - im * half_im[i]
        zs_im[2, i] = re * half_im[i] + im * half_re[i]


def commit(z_re, z_im, zs_re, zs_im):
    """The step is taken: the phasors at t + h become those at t."""
    for i in range(z_re.shape[0]):
        z_re[i] = zs_re[2, i]
        z_im[i] = zs_im[2, i]


def dof(c_re, c_im, omega, z_re, z_im, lane, d):
    """Degree of freedom ``d``'s (value, rate, acceleration) from the lane's phasors z:
    Re(c z), Re(i w c z), Re(-w^2 c z) summed over the components."""
    v = r = a = 0.0
    cr, ci = c_re[lane, d], c_im[lane, d]
    w_lane = omega[lane]
    for i in range(w_lane.shape[0]):
        w, zr, zi = w_lane[i], z_re[i], z_im[i]
        re = cr[i] * zr - ci[i] * zi
        im = cr[i] * zi + ci[i] * zr
        v += re
        r -= w * im
        a -= w * w * re
    return (v, r, a)


def values_and_rates(c_re, c_im, omega, z_re, z_im, lane, out):
    """Every row's (value, rate) into ``out`` (rows, 2), as ``dof`` gives them, in one pass
    over the components (each phasor read once for all the rows)."""
    rows = out.shape[0]
    for d in range(rows):
        out[d, 0] = 0.0
        out[d, 1] = 0.0
    w_lane = omega[lane]
    cr, ci = c_re[lane], c_im[lane]
    for i in range(w_lane.shape[0]):
        w, zr, zi = w_lane[i], z_re[i], z_im[i]
        for d in range(rows):
            out[d, 0] += cr[d, i] * zr - ci[d, i] * zi
            out[d, 1] -= w * (cr[d, i] * zi + ci[d, i] * zr)


# -- Drake's fixed-step integrators -------------------------------------------------------


def rk3_stage2(x, k1, h, out):
    """RK3's second stage state: x + h/2 k1."""
    for j in range(x.shape[0]):
        out[j] = x[j] + 0.5 * h * k1[j]


def rk3_stage3(x, k1, k2, h, out):
    """RK3's third stage state: x - h k1 + 2 h k2."""
    for j in range(x.shape[0]):
        out[j] = x[j] - h * k1[j] + 2.0 * h * k2[j]


def rk3_update(x, k1, k2, k3, h):
    """RK3's step, in place: x + h/6 (k1 + 4 k2 + k3)."""
    for j in range(x.shape[0]):
        x[j] = x[j] + h / 6.0 * (k1[j] + 4.0 * k2[j] + k3[j])


def rk2_predict(x, k1, dt, out):
    """Heun's predictor, x + dt k1 (Drake's ``RungeKutta2Integrator``)."""
    for j in range(x.shape[0]):
        out[j] = x[j] + k1[j] * dt


def rk2_correct(x, predicted, k1, k2, dt):
    """Heun's corrector, in place, in Drake's order of operations: the predicted state plus
    dt/2 k2 - dt/2 k1 (= x + dt/2 (k1 + k2))."""
    for j in range(x.shape[0]):
        x[j] = predicted[j] + (k2[j] * (dt / 2) + k1[j] * (-dt / 2))


# -- Drake's DiscreteTimeDelay ------------------------------------------------------------


def next_sample_time(t, period):
    """Drake's next sample time of a periodic event (offset 0) after ``t``
    (``LeafSystem``'s ``GetNextSampleTime``)."""
    k = math.ceil(t / period)
    nt = k * period
    if nt <= t:
        nt = (k + 1) * period
    return nt


def ring(n, value):
    """A delay line of ``n`` samples (n + 1 rows of (x, x', x'')), filled as the diagram's
    start fills it: (value, 0, 0)."""
    r = np.empty((n + 1, 3))
    for j in range(n + 1):
        r[j, 0] = value
        r[j, 1] = 0.0
        r[j, 2] = 0.0
    return r


def ring_from(start, n):
    """A delay line of ``n`` samples copied from its start ``start`` (rows 0..n of (x, x',
    x''), as ``ring_start`` lays them out)."""
    r = np.empty((n + 1, 3))
    for j in range(n + 1):
        for c in range(3):
            r[j, c] = start[j, c]
    return r


def held_slot(k, n):
    """The row that update ``k`` of an ``n``-sample line writes (and reads as held before)."""
    return k % (n + 1)


def delayed_slot(k, n):
    """The row that update ``k`` of an ``n``-sample line releases: the sample of k - n."""
    return (k - n) % (n + 1)


def ring_read(r, slot):
    return (r[slot, 0], r[slot, 1], r[slot, 2])


def ring_write(r, slot, x, x_dot, x_ddot):
    r[slot, 0] = x
    r[slot, 1] = x_dot
    r[slot, 2] = x_ddot


# -- Drake's PidController and its saturated, anti-windup form ----------------------------


def pid(kp, ki, kd, e, e_dot, z):
    """Drake's ``PidController`` output, in its order: kp e + kd e' + ki z."""
    return kp * e + kd * e_dot + ki * z


def saturate(u, limit, back, e):
    """A torque range +-``limit`` after a PID's output ``u``, with back-calculation anti-windup
    of gain ``back`` (``builders.crane3d``'s saturated PID): (the saturated output, the
    integrator's rate z' = e - back u + back sat(u))."""
    saturated = min(max(u, -limit), limit)
    return saturated, e - back * u + back * saturated


# -- the steps and the kernels ------------------------------------------------------------

#: Every function above, registered with numba (derived, so that none is forgotten).
FUNCTIONS = tuple(
    f
    for name, f in list(globals().items())
    if inspect.isfunction(f) and f.__module__ == __name__ and not name.startswith("_")
)
if HAVE_NUMBA:
    for _f in FUNCTIONS:
        register_jitable(_f)


def jitable(*functions) -> None:
    """Register a lane kind's functions with numba (nothing without it)."""
    if HAVE_NUMBA:
        for f in functions:
            register_jitable(f)


def accumulate_tip(sums, height, rate, cargo_x, cargo_z):
    """Add a sample of the tip's height [m], its vertical rate [m/s] and the cargo's
    horizontal coordinates [m] (planar: z = 0) to ``sums`` (each value's sum, then its
    square's)."""
    sums[0] += height
    sums[1] += height * height
    sums[2] += rate
    sums[3] += rate * rate
    sums[4] += cargo_x
    sums[5] += cargo_x * cargo_x
    sums[6] += cargo_z
    sums[7] += cargo_z * cargo_z


def tip_statistics(sums, count, rate_count, out):
    """The crane-tip statistics from ``accumulate_tip``'s sums of ``count`` samples (the rate's
    of ``rate_count``): 2 sigma of the tip's height and of its rate, and of the cargo's
    horizontal position (from the two coordinates' summed variances)."""
    out[0] = significant_from_sums(sums[0], sums[1], count)
    out[1] = significant_from_sums(sums[2], sums[3], rate_count)
    out[2] = math.hypot(
        significant_from_sums(sums[4], sums[5], count),
        significant_from_sums(sums[6], sums[7], count),
    )


jitable(accumulate_tip, tip_statistics)


def _physics_stamp(root=None) -> str:
    """A hash of the sources every kernel calls: the package's physics, systems, lanes,
    parameters and statistics. numba's cache checks only the kernel's own file, so a change to
    a physics function elsewhere would leave a stale compiled kernel on disk; with this stamp any
    change to them recompiles."""
    import hashlib
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent if root is None else Path(root)
    digest = hashlib.sha256()
    for folder in ("physics", "systems", "lanes", "params", "builders", "seas", "landing"):
        for path in sorted((root / folder).glob("*.py")):
            digest.update(path.name.encode())
            digest.update(path.read_bytes())
    for name in ("metrics.py", "_scalar.py", "units.py"):
        digest.update((root / name).read_bytes())
    return digest.hexdigest()


def _install_cache_locators() -> None:
    """numba's in-tree and user-wide cache locators, stamped with ``_physics_stamp`` for the
    kernels of ``cranedrake.lanes`` (put first in numba's list; other functions are not
    touched)."""
    from numba.core import caching

    stamp = _physics_stamp()

    def stamped(base):
        class Locator(base):
            def get_source_stamp(self):
                return (super().get_source_stamp(), stamp)

            @classmethod
            def from_function(cls, py_func, py_file):
                if not getattr(py_func, "__module__", "").startswith("cranedrake.lanes."):
                    return None
                return super().from_function(py_func, py_file)

        Locator.__name__ = Locator.__qualname__ = f"CranedrakeStamped{base.__name__}"
        return Locator

    classes = caching.CacheImpl._locator_classes
    if not any(c.__name__.startswith("CranedrakeStamped") for c in classes):
        classes[:0] = [stamped(caching.InTreeCacheLocator), stamped(caching.UserWideCacheLocator)]


if HAVE_NUMBA:
    _install_cache_locators()


def run_kernel(kernel, *arrays) -> None:
    """Call a lane kernel on its arrays. Interpreted, the MRU's noise (``params.mru.
    reading_noise``) wraps uint64 products by design: numpy's overflow warning is silenced
    here, once for every lane kind."""
    with np.errstate(over="ignore"):
        kernel(*arrays)


def compile_kernel(all_lanes, fastmath=False):
    """A lane kind's loop over lanes compiled by numba (parallel over lanes, cached on disk),
    or None without numba. ``fastmath``: the flags that let the compiler vectorise the sums
    over wave components (reassociation; NaN and inf keep their meaning, so an unreachable
    lane is still detected by its NaN)."""
    if not HAVE_NUMBA:  # pragma: no cover
        return None
    flags = {"reassoc", "contract", "arcp"} if fastmath else False
    return numba.njit(parallel=True, cache=True, fastmath=flags)(all_lanes)


#: The row of the lanes' motion arrays where the motion as the law measures it begins: rows
#: 0-5 are the true motion (``seas.rao.DOFS``), rows SENSED + d its measurement (``sensed``).
SENSED = 6
#: The rows of ``motion_arrays`` below the sensed motions: the air's velocity at the cargo
#: along the crane frame's x and z (``seas.wind.WindComponents``).
WIND_ROWS = (2 * SENSED, 2 * SENSED + 1)


def sensed(lane):
    """The lane's motion as wave components with, below its six rows, the same motions as its
    law reads them: the lane's motion reference unit's stationary output (``lane.mru``,
    ``params.mru.measured_motion``), the true motion without one. (12, n) rows."""
    from cranedrake.params.mru import measured_motion
    from cranedrake.seas.ship_motion import MotionComponents

    m = motion_components(lane.motion)
    # the MRU serves the law: an uncontrolled lane reads the motion not at all
    mru = getattr(lane, "mru", None) if getattr(lane, "feedback", None) is not None else None
    return MotionComponents(
        c=np.concatenate([np.asarray(m.c), measured_motion(m, mru)]), omega=m.omega
    )


def motion_arrays(lanes, components: int = 0) -> dict:
    """The lanes' motions as wave components with their measurements (``sensed``), and below
    them the air's velocity at the cargo (``WIND_ROWS``: a lane's ``wind``, a
    ``seas.wind.WindComponents``, its components after the sea's; none, still air), padded
    with zero amplitudes to the most components of any lane (at least ``components``):
    ``c_re``, ``c_im`` (lanes x 14 x components) and ``omega`` (lanes x components), the
    kernels' arrays."""
    motions = [sensed(lane) for lane in lanes]
    winds = [getattr(lane, "wind", None) for lane in lanes]
    sizes = [m.omega.size + (0 if w is None else w.omega.size) for m, w in zip(motions, winds)]
    ncomp = max(max(sizes), int(components))
    n, rows = len(motions), 2 * SENSED + len(WIND_ROWS)
    arrays = dict(
        c_re=np.zeros((n, rows, ncomp)),
        c_im=np.zeros((n, rows, ncomp)),
        omega=np.zeros((n, ncomp)),
    )
    for i, (m, w) in enumerate(zip(motions, winds)):
        k = m.omega.size
        arrays["c_re"][i, : 2 * SENSED, :k] = m.c.real
        arrays["c_im"][i, : 2 * SENSED, :k] = m.c.imag
        arrays["omega"][i, :k] = m.omega
        if w is not None:
            arrays["c_re"][i, WIND_ROWS[0] :, k : k + w.omega.size] = w.c.real
            arrays["c_im"][i, WIND_ROWS[0] :, k : k + w.omega.size] = w.c.imag
            arrays["omega"][i, k : k + w.omega.size] = w.omega
    return arrays


def check_one_sample_period(periods: set, why: str = "") -> None:
    """Refuse lanes whose controllers sample at different periods (they step together)."""
    require(
        len(periods) <= 1,
        "lanes' sample periods",
        "one sample period h for every lane" + why,
        sorted(periods),
        "sample_period",
    )


def motion_components(motion):
    """A lane's motion as wave components: a ``seas.MotionComponents`` as it is, the thesis's
    harmonics (``params.ShipMotion``) as their components."""
    from cranedrake.params import ShipMotion
    from cranedrake.seas.ship_motion import MotionComponents, from_harmonics

    if isinstance(motion, ShipMotion):
        return from_harmonics(motion)
    require(
        isinstance(motion, MotionComponents),
        "lane motion",
        "a seas.MotionComponents or params.ShipMotion",
        motion,
        "motion",
    )
    return motion


def ring_times(n, h):
    """The times of the samples a line of ``n`` samples must hold at t = 0 to continue a
    history: row j (1..n) is the sample of t_{j-1-n}, released by update j - 1; row 0 the one
    held before update 0, of t_{-1-n} (the kernels' ``held_slot``, ``delayed_slot``). A line
    of none holds the present."""
    if n == 0:
        return np.zeros(1)
    return np.concatenate([[-(n + 1) * h], (np.arange(1, n + 1) - 1 - n) * h])


def ring_start(rows, n, value=0.0, samples=None):
    """The start of a line of ``n`` samples in ``rows`` (an (m + 1, 3) array, m >= n): filled
    as the diagram's start fills it, (value, 0, 0), or with ``samples`` ((n + 1, 3) at
    ``ring_times``: a history continued)."""
    rows[:] = 0.0
    rows[: n + 1] = ring(n, value) if samples is None else samples


def check_history_every(history_every) -> None:
    """Refuse a ``history_every`` that is not a whole number >= 0 (0: no histories)."""
    require(
        isinstance(history_every, int) and history_every >= 0,
        "history_every",
        "a whole number >= 0 (0: no histories)",
        history_every,
        "history_every",
    )


def sample_period_of(arrays: dict, sample_period, history_every) -> float:
    """The batch's h: ``sample_period``, or the controllers' (``arrays["h"]``, removed);
    with ``history_every`` checked."""
    check_history_every(history_every)
    h = arrays.pop("h") if sample_period is None else float(sample_period)
    if h is None:
        raise ValueError("sample_period: give h for a batch without controllers")
    require(math.isfinite(h) and h > 0, "sample_period", "> 0 [s]", h, "sample_period")
    return h


def check_steps(h: float, horizon: float, statistics_from: float) -> tuple:
    """(steps, k_from): the horizon and the statistics' start as whole numbers of steps h."""
    steps = int(round(horizon / h))
    require(
        steps >= 1 and abs(steps * h - horizon) < 1e-9 * max(1.0, horizon),
        "horizon",
        f"a whole number (>= 1) of sample periods h = {h:g} s",
        horizon,
        "horizon",
    )
    k_from = int(round(statistics_from / h))
    require(
        0 <= k_from <= steps and abs(k_from * h - statistics_from) < 1e-9 * max(1.0, horizon),
        "statistics_from",
        f"a whole number of sample periods h = {h:g} s in [0, horizon]",
        statistics_from,
        "statistics_from",
    )
    return steps, k_from
