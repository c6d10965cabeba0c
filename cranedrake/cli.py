"""The ``cranedrake`` command."""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

from cranedrake.advice import show_as_line
from cranedrake.files.interrupt import interrupt_at_steps
from cranedrake.files.outputs import output_folder, save_png


def _reproduce(args) -> int:
    from cranedrake.figures import estimate, reproduce, select

    only = [s.strip() for s in args.only.split(",") if s.strip()] if args.only else None
    names = select(only)
    output_folder(args.out)
    start = time.perf_counter()
    procs = max(1, min(args.jobs, len(names)))  # as the pool runs them
    print(
        f"cranedrake reproduce: {', '.join(names)} -> {args.out}/ "
        f"({procs} process{'es' if procs > 1 else ''}; about "
        f"{estimate(names, args.jobs) / 60:.1f} min on two idle cores, by the entries' "
        "measured times; each entry is reported as it finishes)",
        flush=True,
    )
    results = reproduce(
        args.out, only=only, jobs=args.jobs, echo=lambda msg: print(msg, flush=True)
    )
    for result in results.values():
        result.print()
    print(
        f"wrote {args.out}/summary.md, {args.out}/summary.json and {args.out}/report.html "
        f"in {time.perf_counter() - start:.1f} s"
    )
    return 0


class Progress:
    """A one-line progress display on a terminal's stderr, shown once a run has taken 2 s."""

    def __init__(self, label: str, delay: float = 2.0, unit: str = "s"):
        self.label, self.delay, self.unit = label, delay, unit
        self.start = time.perf_counter()
        self.shown = False
        self.enabled = sys.stderr.isatty()

    def __call__(self, t: float, horizon: float) -> None:
        if not self.enabled or time.perf_counter() - self.start < self.delay:
            return
        self.shown = True
        pct = 100.0 * t / horizon
        where = (
            f"t = {t:.1f} of {horizon:g} s"
            if self.unit == "s"
            else f"{t:g} of {horizon:g} {self.unit}"
        )
        print(
            f"\r  {self.label}: {pct:5.1f} % ({where})",
            end="",
            file=sys.stderr,
            flush=True,
        )

    def close(self):
        if self.shown:
            print(file=sys.stderr)


def shown_value(name: str, value) -> str:
    """A summary value as a person reads it: an angle (a key ending in ``_rad``) in degrees
    with the radians the files hold beside it, an angular rate in deg/s likewise, other
    numbers with the unit their key names."""
    import math

    if not isinstance(value, float):
        return str(value)
    if name.endswith("_rad"):
        return f"{math.degrees(value):.4g} deg ({value:.6g} rad)"
    if name.endswith("_rad_s"):
        return f"{math.degrees(value):.4g} deg/s ({value:.6g} rad/s)"
    for suffix, unit in (("_m_s", "m/s"), ("_pct", "%"), ("_m", "m"), ("_s", "s")):
        if name.endswith(suffix):
            return f"{value:.6g} {unit}"
    return f"{value:.6g}"


def _simulate(args) -> int:
    from cranedrake.files.scenario import load_scenario
    from cranedrake.files.simulate import run_scenario

    scenario = load_scenario(args.scenario)
    out = output_folder(args.out)  # checked before the run, not after it
    print(f"cranedrake simulate: {scenario.name} ({scenario.horizon:g} s) -> {out}/", flush=True)
    progress = Progress(scenario.name)
    try:
        summary = run_scenario(
            scenario,
            out,
            progress=progress,
            echo=lambda m: (progress.close(), print(m, flush=True)),
        )
    finally:
        progress.close()
    files = summary.pop("files")
    for key, value in summary.items():
        for sub, v in value.items() if isinstance(value, dict) else [(None, value)]:
            name = key if sub is None else f"{key}.{sub}"
            print(f"  {name:44s} {shown_value(name, v)}")
    if "strike_time_s" in summary:
        print(
            f"  the cargo struck the boom at t = {summary['strike_time_s']:.3f} s: the run "
            "stopped there"
        )
    print(f"wrote {', '.join(str(out / f) for f in files)}")
    return 0


def _stability(args) -> int:
    import numpy as np

    from cranedrake import stability

    w0 = stability.omega0_from_length(args.length, args.gravity)
    period = 2 * np.pi / w0
    print(
        f"pendulum: l = {args.length:g} m, mu = {args.damping:g} 1/s, w0 = {w0:.5g} rad/s, "
        f"T = {period:.5g} s"
    )
    if (args.gain is None) != (args.delay is None):
        raise ValueError("give both --gain and --delay, or neither (for the chart)")
    if args.gain is not None:
        roots = stability.characteristic_roots(args.gain, args.delay, w0, args.damping)
        right = roots[0]
        print(f"k = {args.gain:g}, tau = {args.delay:g} s (tau/T = {args.delay / period:.4f}):")
        print(
            f"  rightmost root  {right.real:+.6g} {right.imag:+.6g}i 1/s; damping "
            f"{-right.real:.6g} 1/s, damping ratio {-right.real / abs(right):.4g}"
            + ("  (UNSTABLE)" if right.real > 0 else "")
        )
        for r in roots[1 : args.roots]:
            print(f"  next root       {r.real:+.6g} {r.imag:+.6g}i 1/s")
        if args.gain == 0:
            print("  k = 0: no feedback, so the delay does not matter (no best delay)")
            return 0
        tau_best, damp_best = stability.best_delay(args.gain, w0, args.damping)
        print(
            f"  best delay for this k: tau = {tau_best:.5g} s (tau/T = {tau_best / period:.4f}),"
            f" damping {damp_best:.5g} 1/s"
        )
        return 0
    from cranedrake.figures._common import output_dir, plt
    from cranedrake.figures._stability_cases import damping_grid, draw_damping, shade_unstable

    out = output_dir(args.out)
    progress = Progress("stability chart", unit="delays")
    try:
        k, tau_T, dmap = damping_grid(w0, args.damping, 2.0, 0.95, 160, progress=progress)
    finally:
        progress.close()
    fig, ax = plt.subplots(figsize=(7, 5))
    draw_damping(fig, ax, k, tau_T, dmap)
    shade_unstable(ax, k, tau_T, dmap)
    ax.set_xlabel("tau / T")
    ax.set_ylabel("gain k")
    ax.set_title(f"l = {args.length:g} m, mu = {args.damping:g} 1/s (red: unstable)")
    path = save_png(out / "stability_chart.png", fig)
    plt.close(fig)
    first = stability.first_instability_delay(0.05, w0, args.damping, 2 * period)
    print(f"  k = 0.05 first loses stability at tau = {first:.5g} s (tau/T = {first / period:.4f})")
    print(f"wrote {path}")
    return 0


def _operability(args) -> int:
    import shutil

    from cranedrake.files.outputs import MARKER, staged
    from cranedrake.lanes.study import StudyProgress, study_folder_foreign, study_lock
    from cranedrake.operability import run_operability
    from cranedrake.operability.file import load_study
    from cranedrake.operability.report import answer_lines, write_outputs

    study = load_study(args.study)  # every check before any run
    out = output_folder(args.out)
    chunks = out / f"{study.name}.chunks"
    report = out / study.name  # checked now, not after the runs: a commit would refuse it
    if report.exists() or report.is_symlink():
        earlier = report.is_dir() and (
            (report / MARKER).exists()
            or (report / "operability.html").exists()
            or not any(report.iterdir())
        )
        if not earlier:
            raise ValueError(
                f"{report} exists and is not a study report's folder: the report would "
                "replace it; move it away or choose another output folder (or study name)"
            )
    if args.fresh and chunks.exists():
        foreign = study_folder_foreign(chunks)
        if foreign is not None:
            raise ValueError(
                f"--fresh: {chunks} is not a study's folder of finished runs ({foreign}); "
                "nothing was removed: move it away or choose another output folder"
            )
        with study_lock(chunks):  # not under a run that holds it
            shutil.rmtree(chunks)
    where = args.scheduler or "in-process"
    print(
        f"cranedrake operability: {study.name} -> {out}/{study.name}/ ({where}; finished "
        f"runs kept in {chunks}/, so an interrupted study resumes)",
        flush=True,
    )
    progress = StudyProgress(study.name)
    try:
        result = run_operability(
            study,
            chunks,
            scheduler=args.scheduler,
            workers=args.workers,
            chunk_size=args.chunk_size,
            progress=progress,
            echo=lambda m: print(f"  {m}", flush=True),
        )
    except KeyboardInterrupt:
        progress.close()
        print(
            f"  the finished runs are kept in {chunks}/: the same command resumes from them",
            file=sys.stderr,
            flush=True,
        )
        raise
    finally:
        progress.close()
    with staged(out, replaces=(study.name,)) as stage:
        folder = stage.path / study.name
        folder.mkdir()
        write_outputs(result, folder)
    print(
        f"  {sum(len(r.computed) for r in result.run)} chunks run now, "
        f"{sum(len(r.resumed) for r in result.run)} found done, in {len(result.run)} rounds "
        f"of the Hs bracketing ({int(result.evaluation.ran.sum())} of "
        f"{result.evaluation.ran.size} cells); study {result.wall_s:.1f} s"
    )
    for line in answer_lines(result):
        print(f"  {line}")
    print(f"wrote {out / study.name}/operability.html and its CSV, PNG and summary.json")
    return 0


def _rao(args) -> int:
    from cranedrake import hull

    summary = hull.run(args.hull, args.out, progress=sys.stderr.isatty())
    print(f"{summary['name']}: {summary['source']}")
    print(
        f"  displacement {summary['mass'] / 1000:.0f} t, draft {summary['draft']:.2f} m, "
        f"GM {summary['gm']:.3f} m, roll period {summary['roll_period_s']:.2f} s "
        f"({int(summary['panels'])} panels, lid {int(summary['lid_panels'])})"
    )
    print(
        f"  KG {summary['draft'] + summary['z_g']:.3f} m above the keel, "
        f"KB + BM {summary['draft'] + summary['z_g'] + summary['gm']:.3f} m"
    )
    for name in summary["files"]:
        print(f"wrote {Path(args.out) / name}")
    return 0


def _realtime_note(scenario, alone: bool) -> None:
    url = scenario.realtime.lcm_url
    if alone and url.startswith("memq://"):
        print(
            f"  note: {url} is this process's bus only: nothing outside it is heard. Give "
            "realtime.lcm_url your network's udpm:// URL to reach a crane or another "
            "program, or run both halves here with cranedrake hil.",
            file=sys.stderr,
        )


def _load_realtime(path):
    from cranedrake.files.scenario import ScenarioError, load_scenario

    scenario = load_scenario(path)
    if scenario.realtime is None:
        raise ScenarioError(
            f"{scenario.name}: no realtime section; add one (realtime: {{}} takes the "
            "defaults: memq://, 5 ms sensors, the controller's period for the commands)"
        )
    return scenario


def _realtime_start(args, path: str, what: str) -> tuple:
    """(scenario, duration, output folder, progress) of a real-time program, announced."""
    scenario = _load_realtime(path)
    duration = args.duration or scenario.horizon
    out = output_folder(args.out)
    print(f"cranedrake {args.command}: {scenario.name} on {scenario.realtime.lcm_url}, {what}, "
          f"for {duration:g} s", flush=True)  # fmt: skip
    _realtime_note(scenario, alone=args.command != "hil")
    return scenario, duration, out, Progress(scenario.name)


def _controller(args) -> int:
    from cranedrake.realtime.programs import run_controller

    scenario, duration, out, progress = _realtime_start(args, args.config, "commands every "
                                                        "command period")  # fmt: skip
    log = out / f"{scenario.name}_controller_log.npz"
    try:
        run = run_controller(scenario, duration, args.realtime_rate, log, progress)
    finally:
        progress.close()
    modes = run.modes()
    changes = [f"{run.t[0]:.3f} s {modes[0]}"] + [
        f"{run.t[i]:.3f} s {modes[i]}" for i in range(1, len(modes)) if modes[i] != modes[i - 1]
    ]
    print(f"  modes: {'; '.join(changes)}")
    print(f"  real-time rate achieved: {run.rate_achieved:.3f}")
    print(f"wrote {log}")
    return 0


def _plant_sim(args) -> int:
    from cranedrake.files.outputs import save_png
    from cranedrake.realtime.programs import parse_silent, record_figure, run_plant_sim

    scenario, duration, out, progress = _realtime_start(args, args.scenario, "the crane's "
                                                        "sensors out, its commands in")  # fmt: skip
    try:
        rec = run_plant_sim(scenario, duration, args.realtime_rate, parse_silent(args.silent),
                            progress)  # fmt: skip
    finally:
        progress.close()
    files = [rec.to_csv(out / f"{scenario.name}_plant_sim.csv"),
             save_png(out / f"{scenario.name}_plant_sim.png",
                      record_figure(rec, f"{scenario.name}: the simulated crane"))]  # fmt: skip
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _hil(args) -> int:
    import json

    import numpy as np

    from cranedrake.files.outputs import save_png, write_text
    from cranedrake.realtime.message_log import MessageLog, replay
    from cranedrake.realtime.programs import (
        message_set,
        parse_silent,
        record_figure,
        run_scenario_hil,
    )

    silent = parse_silent(args.silent)
    scenario, duration, out, _ = _realtime_start(args, args.scenario, "the controller and "
                                                 "the simulated crane")  # fmt: skip
    rt = scenario.realtime
    log = MessageLog(message_set(scenario))
    hil = run_scenario_hil(scenario, duration, args.realtime_rate, silent, log)
    log_path = log.save(out / f"{scenario.name}_hil_log.npz")
    rec = replay(log_path)
    jitter = hil.jitter_ms(rt.command_period)
    summary = {
        "rate_achieved": min(hil.rate_achieved.values()),
        "latency_ms_median": float(np.median(hil.latency)) * 1e3,
        "jitter_ms_median": jitter["median"],
        "jitter_ms_p99": jitter["p99"],
        "watchdog_hold_after_s": [hil.hold_after(a, rt.sensor_period) for a, _ in silent],
        "peak_cable_angle_rad": float(np.max(np.abs(hil.theta))),
    }
    if hil.phi is not None:
        summary["peak_out_of_plane_angle_rad"] = float(np.max(np.abs(hil.phi)))
    for key, value in summary.items():
        print(f"  {key:32s} {value}")
    files = [log_path, rec.to_csv(out / f"{scenario.name}_hil.csv"),
             save_png(out / f"{scenario.name}_hil.png",
                      record_figure(rec, f"{scenario.name}: the message log replayed")),
             write_text(out / f"{scenario.name}_hil_summary.json",
                        json.dumps(summary, indent=2) + "\n")]  # fmt: skip
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _replay(args) -> int:
    from cranedrake.files.outputs import save_png
    from cranedrake.realtime.message_log import replay
    from cranedrake.realtime.programs import record_figure

    path = Path(args.log)
    rec = replay(path)
    out = output_folder(args.out)
    stem = path.stem
    files = [rec.to_csv(out / f"{stem}.csv"),
             save_png(out / f"{stem}.png", record_figure(rec, f"{stem}: replayed"))]  # fmt: skip
    print(f"cranedrake replay: {rec.t.size} sensor messages over {rec.horizon:.3f} s")
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cranedrake",
        description="Pendulation control of ship-mounted cranes (Drake systems framework).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    rep = sub.add_parser(
        "reproduce",
        help="reproduce the thesis's figures and numbers",
        description="Run the thesis's figures; write PNG, CSV/NPZ, "
        "summary.md and summary.json to the output folder.",
    )
    rep.add_argument("--out", default="results", help="output folder (default: results/)")
    rep.add_argument("--only", default="", help="comma-separated figure names, e.g. fig6_5")
    rep.add_argument("--jobs", type=int, default=2, help="worker processes (default: 2)")
    rep.set_defaults(func=_reproduce)
    sim = sub.add_parser(
        "simulate",
        help="run a scenario file (see scenarios/)",
        description="Run a YAML scenario: writes CSV, NPZ, a figure and a "
        "summary (peak and RMS cable angle, reduction against "
        "the same scenario uncontrolled, boom travel and rate).",
    )
    sim.add_argument(
        "scenario", help="the scenario file, e.g. scenarios/tacs_fig6_5_controlled.yaml"
    )
    sim.add_argument("--out", default="results", help="output folder (default: results/)")
    sim.set_defaults(func=_simulate)
    stab = sub.add_parser(
        "stability",
        help="stability chart, or the roots at one (k, tau)",
        description="Linear stability of the delayed-feedback loop (eq 5.6): "
        "with --gain and --delay, the rightmost roots and the "
        "damping; otherwise the chart over (k, tau / T).",
    )
    stab.add_argument("--length", type=float, required=True, help="cable length l [m]")
    stab.add_argument("--damping", type=float, default=0.0, help="mu [1/s] (default 0)")
    stab.add_argument(
        "--gravity",
        type=float,
        default=9.81456,
        help="g [m/s^2] (default: the thesis's 32.2 ft/s^2)",
    )
    stab.add_argument("--gain", type=float, help="feedback gain k, -1 < k < 1")
    stab.add_argument("--delay", type=float, help="delay tau [s]")
    stab.add_argument("--roots", type=int, default=4, help="roots to list (default 4)")
    stab.add_argument("--out", default="results", help="output folder for the chart")
    stab.set_defaults(func=_stability)
    ops = sub.add_parser(
        "operability",
        help="which seas the crane can work in (a study file)",
        description="Run an operability study (see studies/): every sea state "
        "of its grid, seeds and controllers through the batch "
        "engine; write the limiting Hs, percent operability, the "
        "gain schedule and an HTML report.",
    )
    ops.add_argument("study", help="the study file, e.g. studies/tacs_operability.yaml")
    ops.add_argument("--out", default="results", help="output folder (default: results/)")
    ops.add_argument(
        "--scheduler",
        default=None,
        help="run on Dask: 'local' (a LocalCluster of --workers processes) or a "
        "scheduler address such as tcp://host:8786 (default: in this "
        "process, on every core)",
    )
    ops.add_argument(
        "--workers",
        type=int,
        default=2,
        help="LocalCluster processes with --scheduler local (default: 2)",
    )
    ops.add_argument(
        "--chunk-size",
        type=int,
        default=64,
        help="runs per chunk, the unit of resumption (default: 64)",
    )
    ops.add_argument(
        "--fresh",
        action="store_true",
        help="discard the finished runs of an earlier attempt and start again",
    )
    ops.set_defaults(func=_operability)
    rao = sub.add_parser(
        "rao",
        help="a hull's RAOs by potential flow (a hull file, see cranedrake/data/hulls/)",
        description="Compute a hull's motion RAOs with Capytaine (boundary elements; "
        "pip install 'cranedrake[hull]'): write the table as CSV and NetCDF, the RAO plots "
        "and a summary. Cached by the hull file's content.",
    )
    rao.add_argument("hull", help="the hull file, e.g. cranedrake/data/hulls/tacs1.yaml")
    rao.add_argument("--out", default="results", help="output folder (default: results/)")
    rao.set_defaults(func=_rao)
    for name, key, what in (
        ("controller", "config", "the controller alone, reading the crane's sensors and "
         "publishing its commands over LCM in real time"),
        ("plant-sim", "scenario", "the simulated crane alone (the hardware's stand-in), "
         "publishing its sensors and applying the commands it receives, in real time"),
        ("hil", "scenario", "the controller and the simulated crane together in this process "
         "over the scenario's bus, in real time: the message log, its record and the loop's "
         "figures"),
    ):  # fmt: skip
        cmd = sub.add_parser(name, help=what, description=f"Run {what} (a scenario file with "
                             "a realtime section; docs/realtime.md).")  # fmt: skip
        cmd.add_argument(key, help="the scenario file with a realtime section")
        cmd.add_argument("--duration", type=float, default=None,
                         help="seconds to run (default: the scenario's horizon_s)")  # fmt: skip
        cmd.add_argument("--realtime-rate", type=float, default=1.0,
                         help="the pace against the wall clock (default 1)")  # fmt: skip
        cmd.add_argument("--out", default="results", help="output folder (default: results/)")
        if name != "controller":
            cmd.add_argument("--silent", default="",
                             help="the crane's sensors silent in START:END[,START:END] s "
                             "(the watchdog's test)")  # fmt: skip
        cmd.set_defaults(func={"controller": _controller, "plant-sim": _plant_sim,
                               "hil": _hil}[name])  # fmt: skip
    rep_log = sub.add_parser("replay", help="a message log as a record (CSV) and a plot",
                             description="Replay a message log (cranedrake controller or hil) "
                             "into a record: its CSV and a plot.")  # fmt: skip
    rep_log.add_argument("log", help="the message log (.npz)")
    rep_log.add_argument("--out", default="results", help="output folder (default: results/)")
    rep_log.set_defaults(func=_replay)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with interrupt_at_steps(), warnings.catch_warnings():
            warnings.showwarning = show_as_line
            return args.func(args)
    except KeyboardInterrupt:
        # Every writer stages or renames, so nothing half-written is left behind.
        print("cranedrake: interrupted; no results were changed", file=sys.stderr)
        return 130
    except (ValueError, TypeError, OSError, RuntimeError) as exc:
        # A user's mistake (a bad scenario, an out-of-range value, an unreachable target, a
        # pose outside the workspace) ends in one line, not a traceback.
        message = " ".join(str(exc).split())
        print(f"cranedrake: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
