"""Drake's linearization of the crane loop against the characteristic equation.

The crane diagram opened at its delay line, linearized by Drake, discretized at h = tau / N
and closed with the delay as a shift register (``cranedrake.stability.linearization``): its
rightmost
root converges to ``stability.rightmost_root`` as h shrinks; the observed order is printed.
Then the same with the boom on its PID (the full loop of Figs 6.5, 6.7): how far the boom's
finite tracking bandwidth moves the rightmost root from the ideal-boom prediction, which is
all the thesis analyses.
"""

from __future__ import annotations

from cranedrake import params, stability
from cranedrake.builders import BoomDrive
from cranedrake.figures._common import FigureResult, Row, script_main
from cranedrake.stability.linearization import convergence, observed_order

STEPS = (50, 100, 200)


def run(out="results") -> FigureResult:
    result = FigureResult(
        "linear_crosscheck", "sampled Drake linearization vs the characteristic equation", None
    )
    for name, crane, law in (
        ("scale", params.scale_model(), params.SCALE_CONTROL),
        ("tacs", params.tacs1(), params.TACS_CONTROL),
    ):
        cargo = crane.cargo
        exact = stability.rightmost_root(
            law.gain, law.delay, cargo.natural_frequency, cargo.damping
        )
        ideal = convergence(crane, law.gain, law.delay, STEPS)
        errors = [abs(r.root - exact) for r in ideal]
        pid = convergence(crane, law.gain, law.delay, STEPS[-1:], BoomDrive.PID)[0]
        tag = f"k = {law.gain}, tau = {law.delay} s"
        result.rows += [
            Row(f"rightmost_real_{name}", exact.real, "1/s", note=f"{name}, {tag}, eq 5.6"),
            Row(
                f"sampled_real_{name}",
                ideal[-1].root.real,
                "1/s",
                note=f"Drake, ideal boom, h = tau/{STEPS[-1]}",
            ),
            Row(
                f"order_{name}",
                observed_order(errors),
                "",
                note=f"h = tau/{STEPS[0]}..tau/{STEPS[-1]}",
            ),
            Row(
                f"pid_shift_real_{name}",
                pid.root.real - ideal[-1].root.real,
                "1/s",
                note="PID boom minus ideal boom, same h",
            ),
            Row(f"pid_shift_imag_{name}", pid.root.imag - ideal[-1].root.imag, "rad/s"),
        ]
    return result


main = script_main(run, __doc__)
