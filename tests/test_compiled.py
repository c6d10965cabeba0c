"""The compiled systems (``cranedrake.systems.compiled``: the same functions evaluated in C++)
against the Python LeafSystems they stand for: the same derivatives and outputs at random
states and inputs, the same feedthrough, scalar conversion, and whole runs that agree."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.systems import (
    BoomCargoPlant,
    BoomTipKinematics,
    CargoPendulum,
    DelayedFeedbackLaw,
)
from cranedrake.systems.compiled import (
    CompiledBoomCargoPlant,
    CompiledBoomTipKinematics,
    CompiledCargoPendulum,
    CompiledDelayedFeedbackLaw,
)

CRANE = params.tacs1()


def _pairs():
    law = params.TACS_CONTROL
    return [
        (BoomCargoPlant(CRANE, 3.0e5), CompiledBoomCargoPlant(CRANE, 3.0e5)),
        (CargoPendulum(CRANE.cargo), CompiledCargoPendulum(CRANE.cargo)),
        (BoomTipKinematics(CRANE.boom), CompiledBoomTipKinematics(CRANE.boom)),
        (DelayedFeedbackLaw(CRANE, law), CompiledDelayedFeedbackLaw(CRANE, law)),
    ]


def _random_inputs(system, context, rng):
    """Small ship motions, a boom near its nominal angle, torques of the holding order."""
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        name, size = port.get_name(), port.size()
        if name == "boom_torque":
            value = rng.uniform(-3e7, 3e7, size)
        elif name == "boom":
            value = np.array([CRANE.boom.luff_angle, 0.0, 0.0]) + rng.uniform(-0.05, 0.05, 3)
        elif name == "tip":
            value = np.concatenate(([CRANE.boom.nominal_tip_x, 40.0], rng.uniform(-1, 1, 4)))
        else:
            value = rng.uniform(-0.1, 0.1, size)
        port.FixValue(context, value)


@pytest.mark.parametrize("index", range(4))
def test_compiled_twin_has_the_python_systems_ports_derivatives_and_outputs(index):
    python, compiled = _pairs()[index]
    names = lambda s, kind: [  # noqa: E731
        getattr(s, f"get_{kind}_port")(i).get_name()
        for i in range(getattr(s, f"num_{kind}_ports")())
    ]
    assert names(compiled, "input") == names(python, "input")
    assert sorted(names(compiled, "output")) == sorted(names(python, "output"))
    rng = np.random.default_rng(22 + index)
    for _ in range(5):
        contexts = [s.CreateDefaultContext() for s in (python, compiled)]
        seed = rng.integers(1 << 30)
        for system, context in zip((python, compiled), contexts):
            _random_inputs(system, context, np.random.default_rng(seed))
        n = python.num_continuous_states()
        if n:
            state = rng.uniform(-0.2, 0.2, n) + ([CRANE.boom.luff_angle, 0, 0, 0] if n == 4 else 0)
            _set_state(python, contexts[0], state)
            _set_state(compiled, contexts[1], state)
            assert compiled.cable_angle(contexts[1]) == python.cable_angle(contexts[0])
            expected = python.EvalTimeDerivatives(contexts[0]).CopyToVector()
            got = compiled.EvalTimeDerivatives(contexts[1]).CopyToVector()[:n]  # then placeholders
            np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
        for i in range(python.num_output_ports()):
            name = python.get_output_port(i).get_name()
            expected = python.get_output_port(i).Eval(contexts[0])
            got = compiled.GetOutputPort(name).Eval(contexts[1])
            np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-9, err_msg=name)


def test_compiled_plant_feeds_through_exactly_what_the_python_one_does():
    """The boom PID's loop through ``boom_state`` must not be an algebraic loop: the compiled
    plant's outputs depend on the torque only where the Python plant's do."""
    python, compiled = _pairs()[0]
    for i in range(python.num_input_ports()):
        inp = python.get_input_port(i).get_name()
        for j in range(python.num_output_ports()):
            out = python.get_output_port(j).get_name()
            c_in = compiled.GetInputPort(inp).get_index()
            c_out = compiled.GetOutputPort(out).get_index()
            if not python.HasDirectFeedthrough(i, j):
                assert not compiled.HasDirectFeedthrough(c_in, c_out), (inp, out)
    torque = compiled.GetInputPort("boom_torque").get_index()
    assert not compiled.HasDirectFeedthrough(
        torque, compiled.GetOutputPort("boom_state").get_index()
    )
    assert compiled.HasDirectFeedthrough(torque, compiled.GetOutputPort("cable").get_index())


def _set_state(system, context, state):
    if len(state) == 4:
        system.set_state(context, *state)
    elif len(state) == 2:
        system.set_cable_state(context, *state)


@pytest.mark.parametrize("index", range(4))
def test_compiled_twin_converts_to_autodiff_and_differentiates_like_the_python_one(index):
    """Every output's derivatives with respect to every input element, by AutoDiffXd on each
    flavour, agree (the compiled diagram converts as the LeafSystem does, for ``Linearize``)."""
    python, compiled = _pairs()[index]
    float_context = python.CreateDefaultContext()
    _random_inputs(python, float_context, np.random.default_rng(5))
    values = [python.get_input_port(i).Eval(float_context) for i in range(python.num_input_ports())]
    total = sum(len(v) for v in values)
    state = {4: [CRANE.boom.luff_angle, 0.05, 0.01, -0.02], 2: [0.05, 0.01], 0: []}[
        python.num_continuous_states()
    ]
    jacobians = []
    for system in (python, compiled):
        ad = system.ToAutoDiffXd()
        context = ad.CreateDefaultContext()
        k = 0
        for i, value in enumerate(values):
            port = ad.GetInputPort(python.get_input_port(i).get_name())
            seeded = [AutoDiffXd(v, np.eye(total)[k + n]) for n, v in enumerate(value)]
            port.FixValue(context, np.array(seeded, dtype=object))
            k += len(value)
        if state:
            inner = (
                context
                if system is python
                else ad.GetMutableSubsystemContext(
                    ad.GetSubsystemByName(f"{compiled.get_name()}_state"), context
                )
            )
            inner.SetContinuousState(np.array([AutoDiffXd(v) for v in state], dtype=object))
        jacobians.append(
            {
                python.get_output_port(j).get_name(): np.array(
                    [
                        o.derivatives() if o.derivatives().size else np.zeros(total)
                        for o in ad.GetOutputPort(python.get_output_port(j).get_name()).Eval(
                            context
                        )
                    ],
                    dtype=float,
                )
                for j in range(python.num_output_ports())
            }
        )
    assert any(np.any(J != 0) for J in jacobians[0].values())
    for name, expected in jacobians[0].items():
        np.testing.assert_allclose(
            jacobians[1][name], expected, rtol=1e-10, atol=1e-9, err_msg=name
        )


@pytest.mark.parametrize(
    "drive, controlled",
    [(BoomDrive.FIXED, False), (BoomDrive.IDEAL, True), (BoomDrive.PID, True)],
)
def test_a_compiled_run_is_the_python_run(drive, controlled):
    """Fig 6.5's resonant sea for 60 s at the controller's fixed steps: the compiled diagram
    and the Python one give the same cable angle to rounding (1e-12 rad), the same boom angle
    and the same number of steps."""
    law = params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(CRANE)
    config = simulator_config("runge_kutta3", law.sample_period, None)
    runs = [
        build_crane_diagram(
            CRANE, motion, law if controlled else None, drive, compiled=compiled
        ).simulate(60.0, theta0=0.02, config=config)
        for compiled in (False, True)
    ]
    assert runs[1].steps == runs[0].steps
    assert np.max(np.abs(runs[0].theta)) > 1e-3  # the cargo moves
    np.testing.assert_allclose(runs[1].theta, runs[0].theta, rtol=0, atol=1e-12)
    np.testing.assert_allclose(runs[1].beta, runs[0].beta, rtol=0, atol=1e-12)


def test_the_3d_systems_compiled_double_path_is_their_python_functions():
    """The 3-D plant's derivatives, the 3-D law's references and the strike geometry on
    doubles go through numba (``lanes.leaf_kernels``); at random states and ship motions they
    are the interpreted functions' to the last bits (1e-13 relative)."""
    from dataclasses import replace

    from cranedrake.lanes import leaf_kernels
    from cranedrake.params.wind import container_drag
    from cranedrake.physics.kinematics3d import strike_geometry, swing_references
    from cranedrake.systems.crane3d_plant import crane3d_accelerations, ship_frame_of

    crane = replace(params.tacs1_3d(slew_angle=0.4), drag=container_drag())  # in a wind
    b = crane.crane.boom
    l = crane.crane.cargo.cable_length
    rng = np.random.default_rng(2212)
    for _ in range(20):
        x = np.concatenate(
            ([0.4, b.luff_angle], rng.uniform(-0.1, 0.1, 2), rng.uniform(-0.05, 0.05, 4))
        )
        motion = rng.uniform(-0.05, 0.05, 18)
        triples = [tuple(motion[3 * i : 3 * i + 3]) for i in range(6)]
        hoist = np.array([l, 0.1, -0.01])
        ts, tl = rng.uniform(-1e7, 1e7, 2)
        wind = rng.uniform(-20.0, 20.0, 3)
        expected = crane3d_accelerations(
            x[:4], x[4:], triples, tuple(hoist), ts, tl, crane.numbers, tuple(wind)
        )
        got = leaf_kernels.crane3d_derivatives(x, motion, hoist, ts, tl, crane.numbers, wind)
        np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-15)
        slew_c = np.array([0.4, 0.01, 0.0])
        luff_c = np.array([b.luff_angle, 0.0, 0.0])
        din, dout = rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.05, 0.05, 3)
        for free, inertial in (
            ((True, True), False),
            ((False, True), False),
            ((True, False), False),
            ((True, True), True),
        ):
            args = (l, slew_c, luff_c, din, dout, 0.1, 0.1, *free)
            args += (b.pivot_distance, b.pivot_angle, b.length, inertial)
            slew, luff, miss = swing_references(ship_frame_of(triples), *args)
            got_slew, got_luff, got_miss = leaf_kernels.swing_references_kernel(motion, *args)
            np.testing.assert_allclose(
                [*got_slew, *got_luff, got_miss], [*slew, *luff, miss], rtol=1e-13, atol=1e-14
            )
        geometry = (l, b.pivot_distance, b.pivot_angle, b.length)
        expected = strike_geometry(x[0], x[1], x[2], x[3], triples, *geometry)
        got = leaf_kernels.strike_geometry_kernel(x, motion, *geometry)
        np.testing.assert_allclose(got, expected, rtol=1e-13)
