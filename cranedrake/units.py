"""Unit conversions, in one place.

The thesis gives most dimensions in feet, inches and pounds. Every preset in
:mod:`cranedrake.params` converts its thesis value once, through these helpers,
with the original value written beside the call. Everything inside the package
is SI: metres, kilograms, seconds, radians.
"""

import math

FOOT = 0.3048  # m, exact
INCH = 0.0254  # m, exact
POUND_MASS = 0.45359237  # kg, exact

#: The gravitational acceleration the thesis uses, 32.2 ft/s^2 (section 5.3), in m/s^2.
THESIS_GRAVITY = 32.2 * FOOT


def ft(value: float) -> float:
    """Feet to metres."""
    return value * FOOT


def inch(value: float) -> float:
    """Inches to metres."""
    return value * INCH


def lb(value: float) -> float:
    """Pounds (mass) to kilograms."""
    return value * POUND_MASS


def deg(value: float) -> float:
    """Degrees to radians."""
    return math.radians(value)
