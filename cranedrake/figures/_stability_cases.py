"""The two cranes of the stability charts (section 5.3): the scale model of Figs 5.2 and
5.3 (l = 3.33 ft, g = 32.2 ft/s^2, mu = 0.01 1/s) and the T-ACS (l = 89 ft, mu = 0)."""

from .. import params

CASES = {
    "scale": ("scale model: l = 3.33 ft, mu = 0.01 1/s", params.scale_model().cargo),
    "tacs": ("T-ACS: l = 89 ft, mu = 0", params.tacs1().cargo),
}
