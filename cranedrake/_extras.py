"""The optional extras: import one, or say which extra installs it."""

from __future__ import annotations

import importlib


def import_extra(module: str, what: str, extra: str = "hull"):
    """``module`` imported, or a ``ValueError`` saying that ``what`` needs it and how to
    install it (``pip install 'cranedrake[extra]'``): a user's missing package is one line."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ValueError(
            f"{what} needs {module}: pip install 'cranedrake[{extra}]' (or {module})"
        ) from None
