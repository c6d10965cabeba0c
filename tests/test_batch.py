"""The batch engine against the Drake diagram it must equal, and against itself interpreted."""

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from cranedrake import params, seas
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.lanes.planar import HAVE_NUMBA, PHYSICS, run_batch
from cranedrake.lanes.planar_inputs import Lane

H = 0.05  # s: the lanes' sample period (tau a whole number of them)


def _random_lanes(count: int, seed: int):
    """Random scenarios: the T-ACS or scale-model crane with its own cable length and
    damping, gains and delays (a quarter of the lanes uncontrolled), and either harmonics near
    the pendulum's frequency or a realised sea state on the T-ACS proxy."""
    rng = np.random.default_rng(seed)
    table = seas.rao.tacs1_proxy()
    lanes = []
    for i in range(count):
        preset = params.tacs1 if i % 2 == 0 else params.scale_model
        base = preset()
        cargo = params.Cargo(
            base.cargo.cable_length * rng.uniform(0.7, 1.3), rng.uniform(0.0, 0.02), base.cargo.mass
        )
        crane = params.design_crane(base.boom, cargo)
        f0 = cargo.natural_frequency_hz
        if i % 3 == 2 and preset is params.tacs1:
            sea = seas.SeaState(
                hs=rng.uniform(0.5, 1.5),
                tp=rng.uniform(7.0, 11.0),
                heading=math.radians(rng.uniform(60, 120)),
                seed=int(seed + i),
                components=80,
            )
            motion = seas.ship_motion.crane_motion(sea, table, params.TACS_CRANE2_POSITION)
        else:
            scale = 1.0 if preset is params.tacs1 else 1.0 / params.SCALE
            motion = params.ShipMotion(
                roll=params.Harmonic(
                    math.radians(rng.uniform(0.3, 1.5)),
                    f0 * rng.uniform(0.8, 1.2),
                    rng.uniform(0, 6),
                ),
                heave=params.Harmonic(0.3 * scale * rng.uniform(0.2, 1.0), 2 * f0, 0.3),
                sway=params.Harmonic(0.2 * scale * rng.uniform(0.0, 1.0), f0 * 0.9, 1.0),
            )
        feedback = None
        if i % 4 != 3:
            tau = round(rng.uniform(0.15, 0.35) * cargo.period / H) * H
            feedback = params.DelayedFeedback(rng.uniform(0.03, 0.3), tau, H)
        lanes.append(Lane(crane, motion, feedback, theta0=rng.uniform(-0.05, 0.05)))
    return lanes


def _diagram_theta(lane: Lane, horizon: float) -> np.ndarray:
    drive = BoomDrive.PID if lane.feedback is not None else BoomDrive.FIXED
    handles = build_crane_diagram(lane.crane, lane.motion, lane.feedback, drive, log_period=H)
    run = handles.simulate(
        horizon, theta0=lane.theta0, config=simulator_config("runge_kutta3", H, None)
    )
    return run.theta


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_ten_random_scenarios_match_the_drake_diagram_over_600_s():
    """Each lane, compiled, gives the diagram's theta(t) (Drake's RK3 at fixed steps of h, the
    same sample-and-hold and PID) within 1e-6 rad over 600 s."""
    lanes = _random_lanes(10, seed=12)
    result = run_batch(lanes, 600.0, history_every=1)
    assert not result.unreachable.any()
    worst = 0.0
    for i, lane in enumerate(lanes):
        theta = _diagram_theta(lane, 600.0)
        assert theta.shape == result.theta[i].shape
        assert np.max(np.abs(theta)) > 1e-3  # the lane does swing
        worst = max(worst, float(np.max(np.abs(result.theta[i] - theta))))
    assert worst < 1e-6


def test_compiled_equals_interpreted_and_statistics_are_the_history_s():
    lanes = _random_lanes(4, seed=3)
    interpreted = run_batch(lanes, 60.0, history_every=1, compiled=False)
    if HAVE_NUMBA:
        compiled = run_batch(lanes, 60.0, history_every=1)
        assert np.allclose(compiled.theta, interpreted.theta, rtol=0, atol=1e-12)
    th = interpreted.theta
    assert np.allclose(interpreted.peak_theta, np.max(np.abs(th), axis=1), rtol=1e-15)
    assert np.allclose(interpreted.significant_theta, 2 * np.std(th, axis=1), rtol=1e-9)
    assert np.allclose(interpreted.boom_travel, np.ptp(interpreted.beta, axis=1), rtol=1e-15)
    # The uncontrolled lane's boom does not move.
    assert interpreted.boom_travel[3] == 0.0


def test_a_lane_out_of_reach_is_flagged_and_the_others_go_on():
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    wild = Lane(crane, motion, params.DelayedFeedback(0.95, 2.5, H), theta0=1.2)
    calm = Lane(crane, motion, params.DelayedFeedback(0.05, 2.5, H))
    result = run_batch([wild, calm], 30.0)
    assert list(result.unreachable) == [True, False]
    assert np.isfinite(result.peak_theta[1])


def test_bad_batches_are_refused():
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    with pytest.raises(params.ParameterError, match="one sample period"):
        run_batch(
            [
                Lane(crane, motion, params.DelayedFeedback(0.05, 2.5, 0.05)),
                Lane(crane, motion, params.DelayedFeedback(0.05, 2.5, 0.01)),
            ],
            10.0,
        )
    with pytest.raises(params.ParameterError, match="whole number"):
        run_batch([Lane(crane, motion, params.DelayedFeedback(0.05, 2.5, 0.05))], 10.01)
    with pytest.raises(ValueError, match="sample_period"):
        run_batch([Lane(crane, motion)], 10.0)
    with pytest.raises(params.ParameterError, match="at least one"):
        run_batch([], 10.0)


def test_the_kernel_calls_the_diagrams_functions():
    """Physics once: the functions the kernel is compiled from are the LeafSystems' own."""
    from cranedrake.physics.kinematics import feedback_boom_reference
    from cranedrake.systems import boom_cargo_accelerations, cargo_angular_acceleration

    for f in (feedback_boom_reference, boom_cargo_accelerations, cargo_angular_acceleration):
        assert f in PHYSICS


def test_strike_time_and_clearance_are_the_diagrams():
    """The T-ACS boom at 40 deg, the cable released at 60 deg on a still ship: the free
    pendulum swings back through the boom's line; the lane stops there, at the diagram's
    strike time. A hanging lane's smallest cargo-to-boom distance is the diagram's."""
    base = params.tacs1(luff_angle=math.radians(40.0))
    still = seas.ship_motion.calm()
    released = Lane(base, still, None, theta0=math.radians(60.0))
    swinging = Lane(
        base, params.tacs1_resonant_motion(base), params.DelayedFeedback(0.05, 2.5, H), theta0=0.02
    )
    result = run_batch([released, swinging], 60.0, sample_period=H, history_every=1)
    config = simulator_config("runge_kutta3", H, None)
    strike = build_crane_diagram(base, still, None, BoomDrive.FIXED, log_period=H).simulate(
        60.0, theta0=released.theta0, config=config
    )
    assert strike.strike_time is not None
    assert result.strike_time[0] == pytest.approx(strike.strike_time, abs=1e-9)
    assert np.isnan(result.strike_time[1])
    run = build_crane_diagram(
        base, swinging.motion, swinging.feedback, BoomDrive.PID, log_period=H
    ).simulate(60.0, theta0=0.02, config=config)
    assert result.min_boom_clearance[1] == pytest.approx(
        run.events["min_boom_clearance_m"], rel=1e-9
    )
    assert np.isnan(result.theta[0, -1])  # the struck lane's history ends at the strike


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_compiled_kernels_are_stamped_with_every_physics_source(tmp_path):
    """numba's disk cache checks only a kernel's own file; the lanes' locators add a hash of
    every source the kernels call, so that a change to a physics function in another module
    recompiles them instead of running the stale kernel (measured: it did, before)."""
    from cranedrake.lanes import crane3d, experiment, planar, stepping

    stamp = stepping._physics_stamp()
    for module in (planar, crane3d, experiment):
        locator = module._compiled._cache._impl.locator
        assert type(locator).__name__.startswith("CranedrakeStamped")
        assert locator.get_source_stamp()[1] == stamp
    # The stamp covers the plant's and the kinematics' files, not only the kernels': a copy of
    # the package has the same stamp, and one changed line in the kinematics changes it.
    root = Path(stepping.__file__).resolve().parent.parent
    copy = tmp_path / "cranedrake"
    shutil.copytree(root, copy, ignore=shutil.ignore_patterns("__pycache__", "data"))
    assert stepping._physics_stamp(copy) == stamp
    kinematics = copy / "physics" / "kinematics.py"
    kinematics.write_text(kinematics.read_text() + "\n# changed\n")
    assert stepping._physics_stamp(copy) != stamp
