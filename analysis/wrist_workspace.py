"""Fig 2.3 (Carpal-wrist workspace); see cranedrake.figures.fig2_3.
Usage: python analysis/wrist_workspace.py [--out DIR]"""

from cranedrake.figures.fig2_3 import main

if __name__ == "__main__":
    main()
