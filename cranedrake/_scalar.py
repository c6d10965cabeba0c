"""Scalar helpers shared by the scalar-generic (float / AutoDiffXd) code."""


def value_of(x) -> float:
    """The float value of a float or an AutoDiffXd (for checks and messages)."""
    return float(x.value()) if hasattr(x, "value") else float(x)
