"""Generators of the result pages under ``docs/``; they import the protocols, never the
reverse."""
