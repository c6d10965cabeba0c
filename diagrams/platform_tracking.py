"""Reproduce thesis Fig 4.9; see cranedrake.figures.fig4_9. Usage: python
diagrams/platform_tracking.py [--out DIR]"""

from cranedrake.figures.fig4_9 import main

if __name__ == "__main__":
    main()
