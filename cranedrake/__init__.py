"""cranedrake: pendulation control of ship-mounted cranes, built on Drake's systems framework.

Thesis: "Cargo Pendulation Reduction on Ship-Mounted Cranes" (see ``shared/thesis``).
"""

__version__ = "0.1.0"
