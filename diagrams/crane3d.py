"""The crane in three dimensions (issue 12); see cranedrake.figures.crane3d.
Usage: python diagrams/crane3d.py [--out DIR]"""

from cranedrake.figures.crane3d import main

if __name__ == "__main__":
    main()
