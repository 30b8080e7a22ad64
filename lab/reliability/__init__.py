"""Reliability under faults and bad input: fuzzing, kills while saving, the soak and noisy
people, measured for ``uwl reproduce reliability`` and ``docs/reliability.md``."""
