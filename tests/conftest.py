import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput


def simulate_pendulum_on_fixed_tip(cargo, theta0, horizon, accuracy=1e-12, log_period=None,
                                   return_steps=False):
    """A CargoPendulum under a still boom tip, integrated by error-controlled RK5.

    Returns (t, theta, theta_dot), and the number of integrator steps if ``return_steps``."""
    from cranedrake.systems import CargoPendulum

    builder = DiagramBuilder()
    pendulum = builder.AddSystem(CargoPendulum(cargo))
    tip = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
    builder.Connect(tip.get_output_port(), pendulum.tip_input)
    log = LogVectorOutput(pendulum.cable_output, builder, log_period or cargo.period / 400)
    diagram = builder.Build()
    sim = Simulator(diagram)
    integrator = ResetIntegratorFromFlags(sim, "runge_kutta5", cargo.period / 10)
    integrator.set_target_accuracy(accuracy)
    pendulum.set_cable_state(pendulum.GetMyMutableContextFromRoot(sim.get_mutable_context()),
                             theta0)
    sim.AdvanceTo(horizon)
    data = log.FindLog(sim.get_context())
    out = data.sample_times(), data.data()[0], data.data()[1]
    return (*out, integrator.get_num_steps_taken()) if return_steps else out
