"""Models calibrated against measurements: the scale experiment's unknowns, their ranges and the
calibration map against Figs 6.4 and 6.6 (``experiment``)."""
