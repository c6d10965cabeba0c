"""Reproduce thesis Fig 6.5; see cranedrake.figures.fig6_5. Usage: python diagrams/fig6_5.py [--out
DIR]"""

from cranedrake.figures.fig6_5 import main

if __name__ == "__main__":
    main()
