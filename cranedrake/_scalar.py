"""Scalar types and helpers shared by the scalar-generic code (the one place for them).

``SCALARS``: the scalar types every cranedrake LeafSystem supports, double and AutoDiffXd
(for ``Linearize``). Symbolic Expression is left out of the systems: they branch on values
(reach checks, quantizers).
"""

from pydrake.autodiffutils import AutoDiffXd

SCALARS = [float, AutoDiffXd]


def value_of(x) -> float:
    """The float value of a float or an AutoDiffXd (for checks and messages)."""
    return float(x.value()) if hasattr(x, "value") else float(x)
