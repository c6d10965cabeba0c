"""Presets against the thesis's numbers, unit conversions, and validation."""

import math

import pytest

from cranedrake import params, units


def test_unit_conversions_are_exact():
    assert units.ft(1.0) == 0.3048
    assert units.inch(12.0) == pytest.approx(units.ft(1.0), rel=1e-15)
    assert units.lb(1.0) == 0.45359237
    assert units.THESIS_GRAVITY == pytest.approx(9.81456, rel=1e-12)


def test_tacs_preset_matches_table_6_1():
    crane = params.tacs1()
    assert crane.cargo.natural_frequency_hz == pytest.approx(0.096, abs=5e-4)  # section 6.1
    assert crane.cargo.damping == 0.0
    assert crane.boom.length == pytest.approx(121 * 0.3048)
    b = crane.boom
    outboard = b.pivot_distance * math.cos(b.pivot_angle)
    height = b.pivot_distance * math.sin(b.pivot_angle)
    assert outboard == pytest.approx(27.17 * 0.3048)
    assert height == pytest.approx((69.83 - 21.81 + 12.0) * 0.3048)
    assert crane.boom.inertia == pytest.approx(b.mass * b.length**2 / 12)


def test_scale_model_preset_matches_section_6_2():
    crane = params.scale_model()
    assert crane.cargo.natural_frequency_hz == pytest.approx(0.495, abs=5e-4)
    assert crane.cargo.damping == 0.01
    assert crane.cargo.mass == pytest.approx(3.0 * 0.45359237)
    assert crane.boom.length == pytest.approx(121 * 0.3048 / 24.175)


def test_resonant_motions():
    crane = params.tacs1()
    m = params.tacs1_resonant_motion(crane)
    assert m.roll.amplitude == pytest.approx(math.radians(1.0))
    assert m.heave.amplitude == pytest.approx(0.3048)
    assert m.heave.frequency_hz == pytest.approx(2 * m.roll.frequency_hz)
    assert m.roll.frequency_hz == pytest.approx(crane.cargo.natural_frequency_hz)
    assert params.tacs1_resonant_motion(crane, 0.15).roll.frequency_hz == pytest.approx(
        1.15 * crane.cargo.natural_frequency_hz
    )
    s = params.scale_model_resonant_motion()
    assert (s.roll.frequency_hz, s.heave.frequency_hz) == (0.5, 1.0)
    assert s.heave.amplitude == pytest.approx(0.5 * 0.0254)


def test_controls_of_the_thesis():
    assert (params.TACS_CONTROL.gain, params.TACS_CONTROL.delay) == (0.05, 2.5)
    assert params.TACS_CONTROL.delay_steps == 250
    assert (params.SCALE_CONTROL.gain, params.SCALE_CONTROL.delay) == (0.5, 0.55)
    assert params.SCALE_CONTROL.delay_steps == 110


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(length=0.0), "boom length"),
        (dict(length=-1.0), "boom length"),
        (dict(luff_angle=0.0), "luff_angle"),
        (dict(luff_angle=math.pi / 2), "luff_angle"),
        (dict(mass=0.0), "boom mass"),
        (dict(inertia=-1.0), "boom inertia"),
        (dict(pivot_distance=0.0), "pivot_distance"),
        (dict(length=float("nan")), "boom length"),
    ],
)
def test_boom_validation_names_the_parameter(kwargs, name):
    base = dict(pivot_distance=10.0, pivot_angle=1.0, length=30.0, luff_angle=0.5, mass=1e4)
    base.update(kwargs)
    with pytest.raises(ValueError, match=name):
        params.Boom(**base)


def test_cargo_mass_and_gravity_validation():
    with pytest.raises(ValueError, match="cargo mass"):
        params.Cargo(1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="gravity"):
        params.Cargo(1.0, 0.0, 1.0, gravity=0.0)
