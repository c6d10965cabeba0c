"""One module per modelled element, each a Drake LeafSystem convertible to AutoDiffXd where it
can sit in a linearized loop (or a factory of Drake primitives). Every system is exported
here."""

from cranedrake.systems.boom_cargo_plant import (
    BoomCargoPlant,
    BoomCargoPlant_,
    boom_cargo_accelerations,
    holding_torque,
    lagrange_terms,
)
from cranedrake.systems.boom_controller import make_boom_pid
from cranedrake.systems.boom_tip import BoomTipKinematics, BoomTipKinematics_
from cranedrake.systems.cable_observer import CableAngleObserver, CableAngleObserver_
from cranedrake.systems.cargo_pendulum import (
    CargoPendulum,
    CargoPendulum_,
    cargo_angular_acceleration,
)
from cranedrake.systems.computed_torque import (
    ComputedTorqueDrive,
    ComputedTorqueDrive_,
    computed_torque,
)
from cranedrake.systems.crane3d_plant import (
    Crane3dPlant,
    Crane3dPlant_,
    crane3d_accelerations,
    crane3d_terms,
    effective_inertias,
    holding_torques_3d,
)
from cranedrake.systems.delayed_feedback import (
    DelayedFeedbackLaw,
    DelayedFeedbackLaw_,
    check_reach,
    make_cable_delay,
)
from cranedrake.systems.euler_rate_integrator import (
    EulerRateIntegrator,
    EulerRateIntegrator_,
    PitchSingularity,
)
from cranedrake.systems.friction import (
    BoomHoldingTorque,
    BoomHoldingTorque_,
    StickSlipFriction,
    StickSlipFriction_,
    holding_torque_now,
    karnopp_friction,
)
from cranedrake.systems.leg_drive import (
    closed_loop_polynomial,
    make_amplifier,
    make_leg_pd,
    make_motors,
)
from cranedrake.systems.motion_reference_unit import MotionReferenceUnit, MotionReferenceUnit_
from cranedrake.systems.platform_deck import LegStates, PlatformDeckMotion, leg_states
from cranedrake.systems.platform_pose import PlatformPose, PlatformPose_, platform_pose
from cranedrake.systems.rate_limiter import (
    PriorityRateLimiter,
    PriorityRateLimiter_,
    priority_rates,
)
from cranedrake.systems.scheduled_delay import (
    ScheduledDelayLine,
    ScheduledDelayLine_,
    scheduled_steps,
)
from cranedrake.systems.sensors import (
    Backlash,
    Backlash_,
    BoomMotorFriction,
    BoomMotorFriction_,
    Encoder,
    Encoder_,
    SampledTiltSensor,
    SampledTiltSensor_,
)
from cranedrake.systems.ship_motion import ShipMotionSource, ShipMotionSource_, harmonic_motion
from cranedrake.systems.swing_feedback3d import SwingFeedbackLaw3d, SwingFeedbackLaw3d_
from cranedrake.systems.wrist_kinematics import (
    WristForwardKinematics,
    WristInverseKinematics,
    WristInverseKinematics_,
)

__all__ = [
    "Backlash",
    "Backlash_",
    "BoomCargoPlant",
    "BoomCargoPlant_",
    "BoomMotorFriction",
    "BoomMotorFriction_",
    "BoomTipKinematics",
    "BoomTipKinematics_",
    "CargoPendulum",
    "BoomHoldingTorque",
    "BoomHoldingTorque_",
    "StickSlipFriction",
    "StickSlipFriction_",
    "holding_torque_now",
    "karnopp_friction",
    "CargoPendulum_",
    "ComputedTorqueDrive",
    "ComputedTorqueDrive_",
    "computed_torque",
    "Crane3dPlant",
    "Crane3dPlant_",
    "SwingFeedbackLaw3d",
    "SwingFeedbackLaw3d_",
    "crane3d_accelerations",
    "crane3d_terms",
    "effective_inertias",
    "holding_torques_3d",
    "DelayedFeedbackLaw",
    "DelayedFeedbackLaw_",
    "Encoder",
    "Encoder_",
    "EulerRateIntegrator",
    "EulerRateIntegrator_",
    "LegStates",
    "CableAngleObserver",
    "CableAngleObserver_",
    "MotionReferenceUnit",
    "MotionReferenceUnit_",
    "PitchSingularity",
    "PlatformDeckMotion",
    "PlatformPose",
    "PlatformPose_",
    "PriorityRateLimiter",
    "PriorityRateLimiter_",
    "priority_rates",
    "SampledTiltSensor",
    "SampledTiltSensor_",
    "ScheduledDelayLine",
    "ScheduledDelayLine_",
    "scheduled_steps",
    "ShipMotionSource",
    "ShipMotionSource_",
    "WristForwardKinematics",
    "WristInverseKinematics",
    "WristInverseKinematics_",
    "boom_cargo_accelerations",
    "cargo_angular_acceleration",
    "check_reach",
    "harmonic_motion",
    "closed_loop_polynomial",
    "holding_torque",
    "lagrange_terms",
    "leg_states",
    "make_amplifier",
    "make_boom_pid",
    "make_cable_delay",
    "make_leg_pd",
    "make_motors",
    "platform_pose",
]
