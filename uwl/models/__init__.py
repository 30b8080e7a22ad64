"""Plants from models: python-control state space, CasADi dynamics, and the LQR reference."""

from __future__ import annotations

from uwl.models.casadi import CasadiPlant, HNotConverged
from uwl.models.linear import LinearPlant
from uwl.models.lqr import Linearisation, LqrController, linearise, lqr_controller

__all__ = [
           "CasadiPlant",
           "HNotConverged",
           "LinearPlant",
           "Linearisation",
           "LqrController",
           "linearise",
           "lqr_controller",
]
