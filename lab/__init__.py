"""The lab: the thesis's protocols, the comparison with reinforcement learning, the
reliability runs and the generators of the result pages.

It lives beside the package, not in it: the wheel ships ``uwl`` and ``plants`` only, and
nothing in them imports the lab. The ``uwl`` command reaches it from a checkout
(``uwl reproduce``, ``uwl compare``, ``uwl pass``).
"""
