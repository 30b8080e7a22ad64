"""Concrete plants for uwl."""

from plants.preference import BUILTIN, Peak, Preference, Region, load_preference
from plants.social import SocialPositioning

__all__ = ["BUILTIN", "Peak", "Preference", "Region", "SocialPositioning", "load_preference"]
