"""The 3-D crane plant: Drake MultibodyPlant inverse dynamics (built independently, its cargo on a
universal joint and a prismatic cable in the boom's frame), the planar reduction, the kinematics
against symbolic differentiation, energy, AutoDiff."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (FixedOffsetFrame, JacobianWrtVariable, MultibodyForces,
                                    PrismaticJoint, RevoluteJoint, RotationalInertia,
                                    SpatialInertia, UnitInertia)
from pydrake import symbolic
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from cranedrake import kinematics3d as k3
from cranedrake.crane3d_multibody import inverse_dynamics_error
from cranedrake import params
from cranedrake.params.crane3d import Crane3d, Slew
from cranedrake.systems import boom_cargo_accelerations
from cranedrake.systems.crane3d_plant import (SHIP_PORTS, Crane3dPlant, crane3d_accelerations,
                                              effective_inertias, holding_torques_3d)

STILL = (0.0, 0.0, 0.0)


def _crane3d(preset=params.tacs1, mu=0.0, axial=0.0, house=4.0e5):
    c = preset()
    c = params.Crane(c.boom, params.Cargo(c.cargo.cable_length, mu, c.cargo.mass), c.pid)
    return Crane3d(c, Slew(house, params.PidGains(0.0, 0.0, 0.0), boom_axial_inertia=axial))


@pytest.mark.parametrize("preset", [params.tacs1, params.scale_model])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_matches_multibody_inverse_dynamics(preset, mu):
    """For random ship motions (six degrees of freedom), states, hoisting and torques, the
    plant's accelerations, put into an independently built MultibodyPlant, give back the slew
    and luff torques and zero torque on the cargo's two hinges (``crane3d_multibody``), with
    and without the drag of eq 5.2, and with a boom that has inertia about its own axis."""
    crane = _crane3d(preset, mu, axial=0.01 * preset().boom.inertia)
    assert inverse_dynamics_error(crane) < 1e-9
