"""The 3-D loop's linearization: held-boom modes, plane coupling, the slew-gain chart and its
cross-check against eq 5.6 (see cranedrake.stability.crane3d, cranedrake.figures.crane3d).
Usage: python analysis/crane3d_stability.py [--out DIR]"""

import argparse

from cranedrake.figures._common import FigureResult
from cranedrake.figures.crane3d_stability import stability_rows
from cranedrake.files.outputs import staged

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results")
    with staged(parser.parse_args().out) as stage:
        result = FigureResult("crane3d", "3-D loop stability", None)
        result.rows = stability_rows(stage.path, result)
    result.print()
