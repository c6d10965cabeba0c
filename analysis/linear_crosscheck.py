"""See cranedrake.figures.linear_crosscheck. Usage: python analysis/linear_crosscheck.py [--out
DIR]"""

from cranedrake.figures.linear_crosscheck import main

if __name__ == "__main__":
    main()
