"""A realisation of the wind at the cargo (issue 28): its one-hour mean at the cargo's height and
the NPD (Froya) gusts about it (``physics.wind``) as a sum of sinusoids, the same representation
as the ship's motion (``seas.ship_motion.MotionComponents``), so that the diagram sums it with
Drake primitives (``AddWind``) and the lanes step it with the sea's phasors
(``lanes.stepping.motion_arrays``).

The gusts are the longitudinal ones only, along the mean wind (ASSUMPTION: the lateral and
vertical turbulence, a fraction of it in the standards, are left out), at one point (the cargo
is small against the gusts' length scales, so their coherence over it is 1). The components
are random-phase sinusoids, one per band of equal width in log f over ``FROYA_BAND_HZ``, each at
a frequency drawn within its band (so that the sum does not repeat), with amplitude
sqrt(2 S(f_i) df_i): their variance is the spectrum's integral over the band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from cranedrake.params._checks import require
from cranedrake.params.wind import FROYA_BAND_HZ, Wind
from cranedrake.physics.wind import froya_spectrum, mean_wind_speed, wind_axes
from cranedrake.seas.ship_motion import STARBOARD, AddComponentSum


@dataclass(frozen=True)
class WindComponents:
    """The air's velocity at the cargo as sinusoids: complex amplitudes ``c`` (2, n) [m/s] of
    its components along the crane frame's x and z (y, the vertical, is still) at the
    frequencies ``omega`` (n,) [rad/s]; the first component is the mean (omega 0)."""

    c: np.ndarray
    omega: np.ndarray

    def velocity(self, t) -> np.ndarray:
        """(3, len(t)): the air's velocity [x, y, z] at the times ``t``."""
        t = np.asarray(t, dtype=float)
        v = (self.c @ np.exp(1j * np.multiply.outer(self.omega, t))).real
        return np.stack([v[0], np.zeros_like(t), v[1]])

    def gust_variance(self) -> float:
        """The gusts' variance along the mean wind [m^2/s^2] (the non-zero frequencies')."""
        gusts = self.omega > 0
        return float(0.5 * np.sum(np.abs(self.c[:, gusts]) ** 2))


def gust_frequencies(wind: Wind) -> tuple:
    """(f, df) [Hz]: the gusts' frequencies, one drawn in each of ``wind.components`` bands of
    equal width in log f over ``FROYA_BAND_HZ``, and the bands' widths (module docstring)."""
    lo, hi = FROYA_BAND_HZ
    edges = np.geomspace(lo, hi, wind.components + 1)
    rng = np.random.default_rng(wind.seed)
    u = rng.uniform(size=wind.components)
    f = edges[:-1] * (edges[1:] / edges[:-1]) ** u
    return f, np.diff(edges)


def wind_components(wind: Wind, plane: float = STARBOARD) -> WindComponents:
    """The realisation of ``wind`` (module docstring) in the frame of a crane whose plane is
    slewed to ``plane`` [rad, from the bow toward starboard; ``seas.crane_motion``'s]."""
    require(isinstance(wind, Wind), "wind", "a params.wind.Wind", wind)
    axis = wind_axes(wind.heading, plane)
    speeds = [complex(mean_wind_speed(wind.mean_speed, wind.height))]
    omegas = [0.0]
    if wind.spectrum == "froya" and wind.mean_speed > 0.0:
        f, df = gust_frequencies(wind)
        amplitude = np.sqrt(2.0 * froya_spectrum(f, wind.mean_speed, wind.height) * df)
        # the phases from a second stream of the same seed
        rng = np.random.default_rng([wind.seed, 1])
        phase = rng.uniform(0.0, 2.0 * np.pi, size=f.size)
        speeds += list(amplitude * np.exp(1j * phase))
        omegas += list(2.0 * np.pi * f)
    speeds = np.asarray(speeds)
    return WindComponents(
        c=np.stack([axis[0] * speeds, axis[2] * speeds]), omega=np.asarray(omegas)
    )


def AddWind(builder: DiagramBuilder, wind: WindComponents, name: str = "wind"):
    """The air's velocity at the cargo as Drake primitives (``AddComponentSum`` and a
    ``MatrixGain`` that picks the two rows' values into [x, 0, z]); returns its output port,
    for the 3-D plant's ``wind`` input."""
    require(isinstance(wind, WindComponents), "wind", "a seas.wind.WindComponents", wind)
    sums = AddComponentSum(builder, wind.c, wind.omega, name)
    pick = np.zeros((3, 6))
    pick[0, 0] = pick[2, 3] = 1.0  # the two rows' values; their rates are not needed
    gain = builder.AddNamedSystem(f"{name}_velocity", MatrixGain(pick))
    builder.Connect(sums, gain.get_input_port())
    return gain.get_output_port()
