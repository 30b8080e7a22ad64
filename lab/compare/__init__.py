"""``uwl compare``: every method on the same start points and seeds, and its report."""
