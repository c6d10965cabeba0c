"""Make the shipped ``tacs1_bem`` RAO table (``cranedrake/data/tacs1_bem_rao.csv``) from the
T-ACS hull file ``cranedrake/data/hulls/tacs1.yaml`` with Capytaine, once (issue 23); also
writes the NetCDF (with Capytaine's dataset), the plots and the summary to ``--out``.

Usage: python analysis/make_tacs1_bem.py [--out results/tacs1_bem]
"""

import argparse
import shutil
from pathlib import Path

from cranedrake import hull

HERE = Path(__file__).resolve().parent.parent
HULL = HERE / "cranedrake" / "data" / "hulls" / "tacs1.yaml"
TABLE = HERE / "cranedrake" / "data" / "tacs1_bem_rao.csv"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/tacs1_bem")
    args = parser.parse_args()
    summary = hull.run(HULL, args.out)
    produced = Path(args.out) / "tacs1_bem_rao.csv"
    tmp = TABLE.with_suffix(".csv.tmp")
    shutil.copyfile(produced, tmp)
    tmp.replace(TABLE)
    for key in (
        "mass",
        "draft",
        "gm",
        "z_g",
        "bm",
        "roll_period_s",
        "panels",
        "lid_panels",
        "solve_s",
    ):
        print(f"  {key:14s} {summary[key]:.6g}")
    print(f"wrote {TABLE}")


if __name__ == "__main__":
    main()
