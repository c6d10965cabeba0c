"""Figs 4.5-4.7 (root loci, chosen poles, step response); see cranedrake.figures.fig4_5_to_4_7.
Usage: python analysis/root_locus.py [--out DIR]"""

from cranedrake.figures.fig4_5_to_4_7 import main

if __name__ == "__main__":
    main()
