"""Wind on the cargo (issue 28; the thesis's conclusions name air resistance as a force its model
leaves out): the wind field at the cargo (``Wind``) and the cargo's drag (``CargoDrag``). SI.

The wind is the offshore standards' (DNV-RP-C205 section 2.3, ISO 19901-1): a one-hour mean
speed U_0 at 10 m above the sea, its profile with height, and the gusts of the NPD (Froya)
spectrum about it (``physics.wind``, ``seas.wind``), blowing from one direction. Every value
here that the thesis does not give is an ASSUMPTION, stated where it is set.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from cranedrake.params._checks import require
from cranedrake.params.landing import Container

#: Air's density at 15 deg C, sea level [kg/m^3] (ISA).
AIR_DENSITY = 1.225
#: ASSUMPTION: a box's drag coefficient with the flow normal to a face (a cube's, Hoerner
#: "Fluid-Dynamic Drag" ch 3: 1.05), for each face of the container.
BOX_DRAG_COEFFICIENT = 1.05
#: The NPD (Froya) spectrum's range of validity [Hz] (DNV-RP-C205 2.3.6.5: 1/2400 < f < 0.5).
FROYA_BAND_HZ = (1.0 / 2400.0, 0.5)
SPECTRA = ("froya", "steady")


@dataclass(frozen=True)
class CargoDrag:
    """The cargo's aerodynamic drag, F = 1/2 rho |v| (C_r v_r e_r + C_t v_t e_t + C_v v_v y)
    for the air's velocity v relative to the cargo, resolved on the swing plane's outward
    radial e_r, its normal e_t and the vertical y (``physics.wind.cargo_air_force``).

    area_radial, area_tangential, area_vertical: the drag areas C_D A [m^2] (>= 0) the flow
        meets along e_r, e_t and y. Zero (the default): no air at all, the thesis's cargo,
        damped by eq 5.2 alone.
    air_density: rho [kg/m^3] (in [0.5, 2]).
    """

    area_radial: float = 0.0
    area_tangential: float = 0.0
    area_vertical: float = 0.0
    air_density: float = AIR_DENSITY

    def __post_init__(self):
        for name in ("area_radial", "area_tangential", "area_vertical"):
            v = getattr(self, name)
            require(
                isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= 1e3,
                name,
                "in [0, 1000] m^2 (a drag area C_D A)",
                v,
            )
        require(
            math.isfinite(self.air_density) and 0.5 <= self.air_density <= 2.0,
            "air_density",
            "in [0.5, 2] kg/m^3",
            self.air_density,
        )

    @property
    def coefficients(self) -> tuple:
        """(k_r, k_t, k_v) = rho C_D A / 2 [kg/m], the physics functions' numbers."""
        half = 0.5 * self.air_density
        return (half * self.area_radial, half * self.area_tangential, half * self.area_vertical)


def container_drag(
    container: Container | None = None, drag_coefficient: float = BOX_DRAG_COEFFICIENT
) -> CargoDrag:
    """The drag of a box cargo hoisted with its length along the swing plane's normal
    (``params.landing.Container``'s convention): the flow along e_r meets its length x height
    side, along e_t its width x height end, the vertical its length x width top (each with
    ``drag_coefficient``). The thesis's 20 ft container: ``container_drag()``, 15.6, 6.2 and
    15.6 m^2 at C_D 1.05 (ASSUMPTION: the container does not turn on its cable; a tag line
    or a rotator holds it so)."""
    c = Container() if container is None else container
    require(
        math.isfinite(drag_coefficient) and 0.0 < drag_coefficient <= 3.0,
        "drag_coefficient",
        "in (0, 3]",
        drag_coefficient,
    )
    cd = drag_coefficient
    return CargoDrag(
        area_radial=cd * c.length * c.height,
        area_tangential=cd * c.width * c.height,
        area_vertical=cd * c.length * c.width,
    )


@dataclass(frozen=True)
class Wind:
    """The wind at the cargo: its one-hour mean speed at 10 m, its heading, the height it is
    read at, and its gusts (``seas.wind.wind_components`` realises it).

    mean_speed: U_0, the one-hour mean wind speed 10 m above the sea [m/s] (in [0, 60]).
    heading: the direction the wind blows toward, relative to the ship [rad], counted as the
        seas' headings are (MSS, ``seas.waves``: 0 toward the bow, pi/2 toward starboard, from
        port), so that a wind sea's wind has its waves' heading. The default, 3 pi/2: from
        starboard, onto a crane reaching over the starboard side.
    height: z, the cargo's height above the sea where the wind is read [m] (in [1, 200]).
        ASSUMPTION (the default): 25 m, a deck crane's tip and cargo over a lighter.
    spectrum: "froya" (the NPD spectrum's gusts about the mean at z) or "steady" (the mean
        alone).
    components: sinusoids of the gusts (in [1, 2000]), spread over ``FROYA_BAND_HZ`` at
        equal steps of log f.
    seed: the gusts' random phases and frequency jitter.
    """

    mean_speed: float
    heading: float = 1.5 * math.pi
    height: float = 25.0
    spectrum: str = "froya"
    components: int = 120
    seed: int = 0

    def __post_init__(self):
        require(
            isinstance(self.mean_speed, (int, float))
            and math.isfinite(self.mean_speed)
            and 0.0 <= self.mean_speed <= 60.0,
            "wind mean_speed",
            "in [0, 60] m/s (the one-hour mean at 10 m)",
            self.mean_speed,
            "mean_speed",
        )
        require(
            math.isfinite(self.heading) and -2 * math.pi <= self.heading <= 2 * math.pi,
            "wind heading",
            "in [-2 pi, 2 pi] rad",
            self.heading,
            "heading",
        )
        require(
            math.isfinite(self.height) and 1.0 <= self.height <= 200.0,
            "wind height",
            "in [1, 200] m above the sea",
            self.height,
            "height",
        )
        require(
            self.spectrum in SPECTRA,
            "wind spectrum",
            f"one of {', '.join(SPECTRA)}",
            self.spectrum,
            "spectrum",
        )
        require(
            isinstance(self.components, int) and 1 <= self.components <= 2000,
            "wind components",
            "an integer in [1, 2000]",
            self.components,
            "components",
        )
        require(
            isinstance(self.seed, int) and self.seed >= 0,
            "wind seed",
            "an integer >= 0",
            self.seed,
            "seed",
        )
