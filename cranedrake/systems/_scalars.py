"""Scalar types every cranedrake LeafSystem supports: double and AutoDiffXd (for
linearization). Symbolic Expression is left out: the systems branch on values (reach checks)."""

from pydrake.autodiffutils import AutoDiffXd

SCALARS = [float, AutoDiffXd]
