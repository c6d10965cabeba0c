"""Scalar types every cranedrake LeafSystem supports: double and AutoDiffXd (for
linearization). Symbolic Expression is left out: the systems branch on values (reach checks)."""

from pydrake.autodiffutils import AutoDiffXd

from .._scalar import value_of  # noqa: F401 (re-exported for the systems)

SCALARS = [float, AutoDiffXd]
