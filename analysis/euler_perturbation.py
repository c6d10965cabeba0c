"""Reproduce thesis Fig 3.2; see cranedrake.figures.fig3_2. Usage: python diagrams/fig3_2.py [--out
DIR]"""

from cranedrake.figures.fig3_2 import main

if __name__ == "__main__":
    main()
