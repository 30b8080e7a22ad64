"""Baselines that uwl is measured against: learners with uwl's interface, and general RL."""
