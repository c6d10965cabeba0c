"""Shared by the scale-model experiment figures (Figs 6.4, 6.6 and the sensor study)."""

from __future__ import annotations

from .. import params
from ..diagrams import build_scale_experiment

#: Fixed-step RK2 at the platform's 1 ms control period: the sampled sensors and the platform
#: loop bound the step anyway (``tests/test_experiment.py`` compares it with RK3).
INTEGRATOR = dict(integrator="runge_kutta2", max_step=1e-3)


def run_experiment(horizon, controlled: bool, sensors=None, detuning: float = 0.0,
                   crane=None, theta0: float = 0.0):
    crane = params.scale_model() if crane is None else crane
    sensors = params.Sensors() if sensors is None else sensors
    feedback = params.SCALE_CONTROL if controlled else None
    handles = build_scale_experiment(crane, params.scale_model_resonant_motion(detuning),
                                     feedback, sensors)
    return handles.simulate(horizon, theta0=theta0, **INTEGRATOR)
