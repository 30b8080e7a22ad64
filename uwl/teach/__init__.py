"""Teach the robot yourself: a person's clicks in a browser teach a learner live (6.5).

:mod:`~uwl.teach.session` holds the session (the walk, the clicks, the log, replay,
checkpoints and statistics) and needs no web framework; :mod:`~uwl.teach.app` serves it
to a browser page (uwl's ``teach`` extra).
"""

from __future__ import annotations

from uwl.teach.session import (
    THESIS_RATES,
    FeedbackStats,
    TeachingSession,
    feedback_stats,
    make_plant,
    replay,
)

__all__ = ["THESIS_RATES", "FeedbackStats", "TeachingSession", "feedback_stats", "make_plant",
           "replay"]
