"""The parts page says what the code does: every part and recipe, and a real description."""

from __future__ import annotations

import re
from pathlib import Path

from plants.cart_pole import CartPole
from uwl import Learner
from uwl.parts import PARTS
from uwl.recipes import RECIPES

PAGE = Path(__file__).resolve().parents[2] / "docs" / "concepts" / "parts.md"


def test_the_page_lists_every_part_with_its_fields_and_needs() -> None:
    text = PAGE.read_text()
    for part in PARTS:
        fields = ", ".join(f"`{f}`" for f in part.fields)
        needs = ", ".join(part.needs) or "-"
        assert re.search(rf"^\| {re.escape(part.name)} \| [^|]+ \| {re.escape(fields)} \| "
                         rf"{re.escape(needs)} \|$", text, re.M), part.name


def test_the_page_lists_every_recipe_with_its_base_and_needs() -> None:
    text = PAGE.read_text()
    for rec in RECIPES.values():
        base = f"`{rec.base}`" if rec.base else "-"
        needs = ", ".join(rec.needs) or "-"
        assert re.search(rf"^\| `{rec.name}` \| [^|]+ \| {re.escape(base)} \| "
                         rf"{re.escape(needs)} \|", text, re.M), rec.name


def test_the_pages_description_is_the_learners_own() -> None:
    assert Learner(CartPole(3)).describe() in PAGE.read_text()
