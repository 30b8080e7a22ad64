"""Social positioning on a Pioneer 2DX (Ch. 7, App. IV-VI): the robot side of the thesis.

One module per concept:

- :mod:`~plants.pioneer.spec`: the robot's published numbers and the thesis's limits;
- :mod:`~plants.pioneer.robot`: the differential drive as a unicycle at 10 Hz (simulation);
- :mod:`~plants.pioneer.sensor`: the tether sensor's model, its inverse and noise (App. V);
- :mod:`~plants.pioneer.estimation`: displacements, heading and ``p`` (App. VI);
- :mod:`~plants.pioneer.controller`: desired speeds (VI-11, VI-12, 7-1), feed-forward;
- :mod:`~plants.pioneer.loop`: the behaviour loop of 7.3 (no simulation inside);
- :mod:`~plants.pioneer.safety`: the safety filter below the emergency stop (new);
- :mod:`~plants.pioneer.people`: a standing person, a corridor walker, and one who reacts
  to the robot (a social force);
- :mod:`~plants.pioneer.simulation`: the world the loop drives in simulation;
- :mod:`~plants.pioneer.plant`: the social positioning plant on the robot;
- :mod:`~plants.pioneer.teacher`: teachers who judge the robot's true position;
- :mod:`~plants.pioneer.braking`: how far the gap closes while the robot brakes;
- :mod:`~plants.pioneer.metrics`: social-navigation measures of a run.
"""

from plants.pioneer.braking import closure_mm
from plants.pioneer.controller import ControllerParams, SocialController, SpeedProfile
from plants.pioneer.estimation import Estimate, WindowEstimator
from plants.pioneer.loop import (
    BehaviourLoop,
    Blackboard,
    EmergencyStop,
    Proposal,
    RawSample,
    RobotIO,
    SocialPositioningBehaviour,
    approach_speeds,
    closing_speed,
    coordinate,
)
from plants.pioneer.metrics import RunMetrics, measure
from plants.pioneer.people import (
    CorridorWalker,
    ReactingWalker,
    SocialForceParams,
    StandingPerson,
    WalkerParams,
)
from plants.pioneer.plant import (
    PioneerSocialPositioning,
    TickTrace,
    reacting,
    standing,
    walking,
)
from plants.pioneer.robot import PioneerRobot, Pose, RobotParams
from plants.pioneer.safety import SafetyFilter, SafetyParams
from plants.pioneer.sensor import Readings, TetherSensor
from plants.pioneer.simulation import World
from plants.pioneer.teacher import SeesTheRobot, TruePositionTeacher

__all__ = [
    "BehaviourLoop",
    "Blackboard",
    "ControllerParams",
    "CorridorWalker",
    "EmergencyStop",
    "Estimate",
    "PioneerRobot",
    "PioneerSocialPositioning",
    "Pose",
    "Proposal",
    "RawSample",
    "ReactingWalker",
    "Readings",
    "RobotIO",
    "RobotParams",
    "RunMetrics",
    "SafetyFilter",
    "SafetyParams",
    "SeesTheRobot",
    "SocialController",
    "SocialForceParams",
    "SocialPositioningBehaviour",
    "SpeedProfile",
    "StandingPerson",
    "TetherSensor",
    "TickTrace",
    "TruePositionTeacher",
    "WalkerParams",
    "WindowEstimator",
    "World",
    "approach_speeds",
    "closing_speed",
    "closure_mm",
    "coordinate",
    "measure",
    "reacting",
    "standing",
    "walking",
]
