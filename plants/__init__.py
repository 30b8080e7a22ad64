"""Concrete plants for uwl."""

from plants.cart_pole import CartPole, cart_pole_env, casadi_cart_pole
from plants.preference import BUILTIN, Peak, Preference, Region, load_preference
from plants.social import SocialPositioning

__all__ = ["BUILTIN", "CartPole", "Peak", "Preference", "Region", "SocialPositioning",
           "cart_pole_env", "casadi_cart_pole", "load_preference"]
