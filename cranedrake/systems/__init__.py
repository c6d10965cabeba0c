"""One module per modelled element, each a Drake LeafSystem convertible to AutoDiffXd
(or a factory of Drake primitives)."""

from .boom_cargo_plant import (BoomCargoPlant, BoomCargoPlant_, boom_cargo_accelerations,
                               holding_torque)
from .boom_controller import make_boom_pid
from .boom_tip import BoomTipKinematics, BoomTipKinematics_
from .cargo_pendulum import CargoPendulum, CargoPendulum_, cargo_angular_acceleration
from .delayed_feedback import DelayedFeedbackLaw, DelayedFeedbackLaw_, make_cable_delay
from .euler_rate_integrator import EulerRateIntegrator, EulerRateIntegrator_, PitchSingularity
from .leg_drive import make_amplifier, make_leg_pd, make_motors
from .platform_pose import PlatformPose, PlatformPose_, platform_pose
from .ship_motion import ShipMotionSource, ShipMotionSource_
from .wrist_kinematics import WristForwardKinematics, WristInverseKinematics, WristInverseKinematics_

__all__ = [
    "BoomCargoPlant", "BoomCargoPlant_", "BoomTipKinematics", "BoomTipKinematics_",
    "CargoPendulum", "CargoPendulum_", "DelayedFeedbackLaw", "DelayedFeedbackLaw_",
    "ShipMotionSource", "ShipMotionSource_", "boom_cargo_accelerations",
    "cargo_angular_acceleration", "holding_torque", "make_boom_pid", "make_cable_delay",
    "EulerRateIntegrator", "EulerRateIntegrator_", "PitchSingularity", "PlatformPose",
    "PlatformPose_", "WristForwardKinematics", "WristInverseKinematics",
    "WristInverseKinematics_", "make_amplifier", "make_leg_pd", "make_motors", "platform_pose",
]
