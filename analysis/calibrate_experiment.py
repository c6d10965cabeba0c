"""Calibration map of the model that should predict the scale-model experiment (Fig 6.6):
its outcome (the controlled peak swing and the boom's peak-to-peak, over the run and its
second half, each the mean of the noise seeds, with their spread) over pairs of the unknowns
the thesis does not give, each within the range the hardware allows
(``cranedrake.calibration.experiment``). Not a fit to one number: the map shows which combinations
reproduce both of the experiment's numbers and which are ruled out.

The reproduce entry ``experiment_model`` draws the default map (six pairs, 7 x 7, 8 seeds);
this script draws any, finer or over every pair of the six unknowns. It runs on the
experiment's lanes (``cranedrake.lanes.experiment``): about 11 s for the platform's record,
then ~0.005 s a run on two cores (every pair at 9 x 9 with 8 seeds: 9720 runs, 51 s).

Writes <out>/calibration_map.csv, .npz and .png (atomically), and prints the cases that
reproduce Fig 6.6.

Usage: python analysis/calibrate_experiment.py [--points N] [--seeds S] [--all-pairs]
       [--out DIR]
"""

import argparse
import csv
import io
import time

from cranedrake.calibration import experiment as em
from cranedrake.figures._common import plt
from cranedrake.figures.experiment_model import map_arrays, map_figure
from cranedrake.files.outputs import output_folder, save_npz, save_png, write_text


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=9, help="grid points per unknown")
    parser.add_argument("--seeds", type=int, default=em.SEEDS, help="noise seeds per case")
    parser.add_argument(
        "--all-pairs",
        action="store_true",
        help="every pair of the six unknowns (default: experiment_model.PAIRS)",
    )
    parser.add_argument("--out", default="results/experiment_model")
    args = parser.parse_args(argv)
    out = output_folder(args.out)
    pairs = em.ALL_PAIRS if args.all_pairs else em.PAIRS
    start = time.perf_counter()
    cases = em.calibration_map(pairs, args.points, seeds=args.seeds)
    print(f"{len(cases)} cases x {args.seeds} seeds in {time.perf_counter() - start:.1f} s")
    arrays = map_arrays(cases)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(arrays))
    for i in range(len(cases)):
        w.writerow([arrays[k][i] for k in arrays])
    write_text(out / "calibration_map.csv", buf.getvalue())
    save_npz(out / "calibration_map.npz", arrays)
    fig = map_figure(cases, pairs, args.points)
    save_png(out / "calibration_map.png", fig)
    plt.close(fig)
    print("cases that reproduce both (whole-run / steady boom peak-to-peak):")
    for u, r in cases:
        if em.reproduces(r) or em.reproduces(r, steady=True):
            print(
                f"  {u}: peak {r['peak_rad']:.3f} +- {r['peak_rad_sd']:.3f}, boom "
                f"{r['boom_pp_rad']:.3f} (steady {r['boom_pp_steady_rad']:.3f}) rad"
            )
    print(f"wrote {out}/calibration_map.csv, .npz and .png")


if __name__ == "__main__":
    main()
