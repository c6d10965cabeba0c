"""Reproduce thesis Fig 6.3; see cranedrake.figures.fig6_3. Usage: python diagrams/fig6_3.py [--out
DIR]"""

from cranedrake.figures.fig6_3 import main

if __name__ == "__main__":
    main()
