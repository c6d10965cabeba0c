"""See cranedrake.figures.fig5_2. Usage: python analysis/stability_chart.py [--out DIR]"""

from cranedrake.figures.fig5_2 import main

if __name__ == "__main__":
    main()
