"""uwl: using-while-learning control.

A controller that learns online, from nothing, from a reward signal or a person's sparse
feedback, and is usable from its first step (Wang, PhD thesis; Ch. 8 generalisation).
"""

from uwl.anchor import GoalAnchor
from uwl.belief import GoalBelief
from uwl.config import LearnerConfig
from uwl.controller import Controller, ControllerCheck, check_controller
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.measurements import Record, StepMeasurement
from uwl.memory import TrainingMemory, Update
from uwl.people import (
    Judge,
    Late,
    Person,
    ReactionDelay,
    distance_to,
    goal_progress,
    make_person,
    reward_progress,
)
from uwl.plant import Plant, PlantCheck, check_plant
from uwl.recipes import Recipe, recipe
from uwl.rewards import GoalReward, LyapunovReward, lyapunov_reward, quantise
from uwl.teacher import ClickTeacher, Delayed, Noisy, RewardTeacher, Sparse, Teacher
from uwl.walk import (
    Step,
    WalkProtocol,
    WalkResult,
    draw_start,
    draw_starts,
    held_top,
    run_walk,
    run_walks,
    success_rate,
)

__version__ = "0.1.0"

__all__ = [
    "ClickTeacher", "Controller", "ControllerCheck", "Delayed", "GoalAnchor", "GoalBelief",
    "GoalReward", "Judge", "Late",
    "Learner", "LearnerConfig", "LyapunovReward", "Noisy", "Person", "Plant", "PlantCheck",
    "ReactionDelay", "Recipe", "Record", "RewardTeacher", "Sparse", "Step", "StepMeasurement",
    "Teacher",
    "TrainingMemory", "Update", "UwlInputError", "WalkProtocol", "WalkResult", "__version__",
    "check_controller", "check_plant", "distance_to", "draw_start", "draw_starts",
    "goal_progress", "held_top", "lyapunov_reward", "make_person", "quantise", "recipe",
    "reward_progress", "run_walk", "run_walks", "success_rate",
]
