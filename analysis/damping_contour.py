"""See cranedrake.figures.fig5_3. Usage: python analysis/damping_contour.py [--out DIR]"""

from cranedrake.figures.fig5_3 import main

if __name__ == "__main__":
    main()
