"""A sea state and its seeded realisation as a sum of wave components.

Conventions (stated here, tested in ``tests/test_seas.py``):

* the wave elevation at the ship's reference point is eta(t) = sum_i a_i cos(w_e,i t + phi_i)
  = Re{sum_i a_i e^{i (w_e,i t + phi_i)}} (time dependence e^{+i w t}, the S175 data's);
* headings follow MSS: the wave direction relative to the ship, 0 = following sea (waves
  travelling the way the ship heads), 180 deg = head sea, 90 deg = waves travelling toward
  starboard (coming from port), 270 deg = coming from starboard;
* the encounter frequency of a ship at speed U is w_e = w - w^2 U cos(beta) / g (deep water);
  it is kept signed, so that a following sea overtaking the ship still has the right phase
  velocity; |w_e| is what an observer on board sees.

The realisation (``realise``): N components, one per equal-width bin of [w_lo, w_hi], each at a
frequency drawn uniformly inside its bin (seeded). Equally spaced frequencies would make the
sea repeat after 2 pi / dw; random frequencies inside the bins make the sum non-periodic
(incommensurate), so a record of any length is a fair sample. Amplitudes a_i = sqrt(2 S(w_i)
dw), phases uniform in [0, 2 pi), and for a short-crested sea each component's direction
drawn from the cos-2s spreading (inverse CDF on a fine grid): a single-summation sea, with one
frequency per direction, so no two components lock in phase. The same seed gives the same sea.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cranedrake.params import require
from cranedrake.seas import spectra

#: Gravity of the deep-water dispersion w^2 = g k [m/s^2]: the RAO data's 9.81 (the thesis's
#: 32.2 ft/s^2 differs by 0.05 %).
G = 9.81


@dataclass(frozen=True)
class SeaState:
    """A sea by its spectrum: significant height ``hs`` [m], peak period ``tp`` [s], JONSWAP's
    ``gamma``, the main wave heading [rad] (MSS convention, module docstring), the cos-2s
    spreading exponent ``spreading`` (None: long-crested), the ``seed`` and the number of
    ``components`` of its realisation, and the frequency band (default: where the spectrum
    holds all but 1e-4 of its energy)."""

    hs: float
    tp: float
    spectrum: str = "jonswap"
    gamma: float = 3.3
    heading: float = math.pi / 2
    spreading: float | None = None
    seed: int = 0
    components: int = 200
    band: tuple[float, float] | None = None

    def __post_init__(self):
        require(
            self.spectrum in spectra.SPECTRA, "spectrum", " | ".join(spectra.SPECTRA), self.spectrum
        )
        spectra.spectrum(self.spectrum, [1.0], self.hs, self.tp, self.gamma)  # checks hs, tp
        require(math.isfinite(self.heading), "heading", "finite [rad]", self.heading)
        if self.spreading is not None:
            require(
                math.isfinite(self.spreading) and 0 < self.spreading <= 1e4,
                "spreading",
                "in (0, 1e4], or None for a long-crested sea",
                self.spreading,
            )
        require(
            isinstance(self.components, int) and 1 <= self.components <= 5000,
            "components",
            "a whole number in [1, 5000]",
            self.components,
        )
        require(
            isinstance(self.seed, int) and self.seed >= 0, "seed", "a whole number >= 0", self.seed
        )
        if self.band is not None:
            lo, hi = self.band
            require(0 < lo < hi, "band", "(w_lo, w_hi) with 0 < w_lo < w_hi [rad/s]", self.band)

    def density(self, omega):
        """S(w) [m^2 s/rad]."""
        return spectra.spectrum(self.spectrum, omega, self.hs, self.tp, self.gamma)

    def frequency_band(self) -> tuple[float, float]:
        if self.band is not None:
            return self.band
        wp = 2 * np.pi / self.tp
        w = np.linspace(0.05 * wp, 8 * wp, 20001)
        cum = np.cumsum(self.density(w))
        cum /= cum[-1]
        return float(w[np.searchsorted(cum, 5e-5)]), float(w[np.searchsorted(cum, 1 - 5e-5)])


@dataclass(frozen=True)
class WaveComponents:
    """A realised sea: per component the wave frequency [rad/s], amplitude [m], phase [rad]
    and heading [rad], and the bin width [rad/s] each stands for."""

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    heading: np.ndarray
    bin_width: float
    sea: SeaState | None = field(default=None, compare=False)

    def encounter(self, speed: float = 0.0) -> np.ndarray:
        """Signed encounter frequencies w_e = w - w^2 U cos(beta) / g [rad/s]."""
        return encounter_frequency(self.omega, self.heading, speed)

    def elevation(self, t, speed: float = 0.0):
        """eta(t) at the ship's reference point [m] (the sum of the module docstring)."""
        t = np.asarray(t, dtype=float)
        we = self.encounter(speed)
        return np.cos(np.multiply.outer(t, we) + self.phase) @ self.amplitude


def encounter_frequency(omega, heading, speed: float):
    """w_e = w - w^2 U cos(beta) / g, signed (module docstring)."""
    require(math.isfinite(speed) and 0 <= speed <= 20.0, "speed", "in [0, 20] m/s", speed)
    w = np.asarray(omega, dtype=float)
    return w - w * w * speed * np.cos(heading) / G


def realise(sea: SeaState) -> WaveComponents:
    """The seeded realisation of ``sea`` (module docstring)."""
    rng = np.random.default_rng(sea.seed)
    lo, hi = sea.frequency_band()
    n = sea.components
    dw = (hi - lo) / n
    omega = lo + dw * (np.arange(n) + rng.uniform(0.0, 1.0, n))
    phase = rng.uniform(0.0, 2 * np.pi, n)
    amplitude = np.sqrt(2.0 * sea.density(omega) * dw)
    if sea.spreading is None:
        heading = np.full(n, sea.heading)
    else:
        grid = np.linspace(-np.pi, np.pi, 20001)
        cdf = np.cumsum(spectra.spreading(grid, sea.spreading))
        cdf /= cdf[-1]
        heading = sea.heading + np.interp(rng.uniform(0.0, 1.0, n), cdf, grid)
    return WaveComponents(
        omega=omega, amplitude=amplitude, phase=phase, heading=heading, bin_width=dw, sea=sea
    )
