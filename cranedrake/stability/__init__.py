"""Linear stability of the crane's loops: the delay equation's roots (``delay_equation``, eqs
5.6-5.11), its maps over (k, tau) (``maps``, Figs 5.2, 5.3), the 3-D loop's stability
(``crane3d``) and Drake's linearisation of the diagrams (``linearization``).

The delay equation's functions are re-exported here: ``stability.rightmost_root``,
``stability.damping_map``, ...
"""

from cranedrake.stability.delay_equation import *  # noqa: F403
from cranedrake.stability.maps import *  # noqa: F403
