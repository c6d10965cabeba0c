"""Calibration map of the model that should predict the scale-model experiment (Fig 6.6):
its outcome (the controlled peak swing and the boom's peak-to-peak, over the run and its
second half) over pairs of the unknowns the thesis does not give, each within the range the
hardware allows (``cranedrake.experiment_model``). Not a fit to one number: the map shows
which combinations reproduce both of the experiment's numbers and which are ruled out.

Writes <out>/calibration_map.csv and calibration_map.png (atomically), and prints the cases
that reproduce Fig 6.6. About 20 s per case on one core; 48 cases on two cores: ~8 min.

Usage: python analysis/calibrate_experiment.py [--points N] [--jobs J] [--out DIR]
"""

import argparse
import csv
import io
import sys

import numpy as np

from cranedrake import experiment_model as em
from cranedrake.figures._common import plt
from cranedrake.outputs import output_folder, save_png, write_text


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=4, help="grid points per unknown")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="results/experiment_model")
    args = parser.parse_args(argv)
    out = output_folder(args.out)

    def progress(done, total):
        print(f"\r  {done}/{total} cases", end="", file=sys.stderr, flush=True)

    cases = em.calibration_map(points=args.points, jobs=args.jobs, progress=progress)
    print(file=sys.stderr)
    names = list(cases[0][0]) + list(cases[0][1]) + ["reproduces", "reproduces_steady"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for u, r in cases:
        w.writerow(list(u.values()) + list(r.values()) + [em.reproduces(r),
                                                          em.reproduces(r, steady=True)])
    write_text(out / "calibration_map.csv", buf.getvalue())
    n = args.points
    fig, axes = plt.subplots(2, len(em.PAIRS), figsize=(5 * len(em.PAIRS), 8), squeeze=False)
    for col, (a, b) in enumerate(em.PAIRS):
        block = cases[col * n * n:(col + 1) * n * n]
        for row, (key, target) in enumerate((("peak_rad", em.TARGET_PEAK),
                                             ("boom_pp_rad", em.TARGET_BOOM_PP))):
            z = np.array([r[key] for _, r in block]).reshape(n, n).T
            ax = axes[row][col]
            im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis",
                           extent=(*em.RANGES[a], *em.RANGES[b]))
            ax.contour(np.linspace(*em.RANGES[a], n), np.linspace(*em.RANGES[b], n), z,
                       levels=[target], colors="w")
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            ax.set_title(f"{key} (white: the experiment's {target:g})")
            fig.colorbar(im, ax=ax)
    fig.suptitle("The experiment model over its unknowns (others nominal)")
    save_png(out / "calibration_map.png", fig)
    plt.close(fig)
    print("cases that reproduce both (whole-run / steady boom peak-to-peak):")
    for u, r in cases:
        if em.reproduces(r) or em.reproduces(r, steady=True):
            print(f"  {u}: {r}")
    print(f"wrote {out}/calibration_map.csv and .png")


if __name__ == "__main__":
    main()
