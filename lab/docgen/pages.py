"""The result pages' templates: Markdown under ``lab/docgen/templates/``, rendered by Jinja2
with the formatters of :mod:`lab.docgen.format` as filters."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import jinja2

from lab.docgen import format as fmt

TEMPLATES = Path(__file__).parent / "templates"


@cache
def environment() -> jinja2.Environment:
    """The one environment every page is rendered in: templates from :data:`TEMPLATES`, the
    formatters as filters (and the spread shapes as globals), no HTML escaping, an undefined
    name an error rather than an empty string."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES),
                             undefined=jinja2.StrictUndefined, autoescape=False,
                             keep_trailing_newline=True, trim_blocks=True,
                             lstrip_blocks=True)
    env.filters.update(fmt.FILTERS)
    env.globals.update(NONE=fmt.NONE, IQR=fmt.IQR, IQR_N=fmt.IQR_N, RANGE=fmt.RANGE,
                       QUARTILES=fmt.QUARTILES, FULL=fmt.FULL)
    return env


def render(template: str, **context: Any) -> str:
    """The page ``template`` (a file name under :data:`TEMPLATES`) rendered with ``context``."""
    return environment().get_template(template).render(**context)
