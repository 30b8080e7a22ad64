"""Generators of the result pages under ``docs/``; they import the protocols, never the
reverse.

Each generator reads its protocol's ``summary.json``, gathers what its page shows and
renders ``templates/PAGE.md.j2`` (:mod:`lab.docgen.pages`); every number on a page is
written by a formatter of :mod:`lab.docgen.format`, and every missing one reads
:data:`lab.docgen.format.NONE`."""
