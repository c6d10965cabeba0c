"""Ctrl-C during a run: stop the simulation at its next step and leave it from Python.

A ``KeyboardInterrupt`` raised by Python's default handler lands wherever the interpreter is,
often inside a Python system's callback that Drake's C++ integrator called; it then has to
cross Drake to get out. ``interrupt_at_steps`` replaces the handler while a command runs:
SIGINT only sets ``INTERRUPTED``; the simulator's monitor (``builders.run_simulation``) ends
the run at the next step and ``run_simulation`` raises ``KeyboardInterrupt`` itself. A second
Ctrl-C interrupts at once. (Light on purpose: the command line imports it before pydrake.)
"""

from __future__ import annotations

import contextlib
import signal
import threading

#: Set by ``interrupt_at_steps``' SIGINT handler: the running simulation stops at its next step.
INTERRUPTED = threading.Event()
#: Set while a simulation runs (``simulating``); a Ctrl-C outside one interrupts at once.
SIMULATING = threading.Event()


def _on_sigint(signum, frame):
    if INTERRUPTED.is_set() or not SIMULATING.is_set():  # a second Ctrl-C, or no run: at once
        raise KeyboardInterrupt
    INTERRUPTED.set()


@contextlib.contextmanager
def simulating():
    """Mark a simulation as running (a Ctrl-C then waits for its next step); on leaving, raise
    ``KeyboardInterrupt`` if one came."""
    SIMULATING.set()
    try:
        yield
    finally:
        SIMULATING.clear()
    if INTERRUPTED.is_set():
        raise KeyboardInterrupt


@contextlib.contextmanager
def interrupt_at_steps():
    """While the block runs, Ctrl-C (SIGINT) stops a running simulation at its next integrator
    step, and ``run_simulation`` then raises ``KeyboardInterrupt`` from Python, outside
    Drake's C++ (an exception raised inside a Python system's callback must cross Drake's
    integrator to get out). A second Ctrl-C interrupts at once. Outside the main thread the
    default handling stays."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    INTERRUPTED.clear()
    old = signal.signal(signal.SIGINT, _on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
        INTERRUPTED.clear()
