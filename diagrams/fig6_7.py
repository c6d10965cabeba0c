"""Reproduce thesis Fig 6.7; see cranedrake.figures.fig6_7. Usage: python diagrams/fig6_7.py [--out
DIR]"""

from cranedrake.figures.fig6_7 import main

if __name__ == "__main__":
    main()
