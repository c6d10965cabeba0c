"""Reproduce thesis Figs 6.4 and 6.6 and the sensor study: the 1/24 scale crane on the
ship-motion platform with its sensors. Usage: python diagrams/scale_model.py [--out DIR]"""

import argparse

from cranedrake.figures import scale_experiment

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results", help="output folder (default: results/)")
    out = parser.parse_args().out
    for result in scale_experiment.run(out):
        result.print()
