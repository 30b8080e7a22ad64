"""The lab's verbs outside a checkout: named by ``uwl --help``, refused with one line."""

from __future__ import annotations

import pytest

import uwl.cli.checkout as checkout
from uwl.cli import main


def test_a_checkout_finds_the_lab() -> None:
    root = checkout.checkout_root()
    assert root is not None and (root / "lab" / "reproduce").is_dir()
    assert checkout.lab_available()


@pytest.mark.parametrize("verb", checkout.LAB_VERBS)
def test_outside_a_checkout_a_lab_verb_says_what_it_needs(
        verb: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(checkout, "lab_available", lambda: False)
    assert main([verb, "one-peak", "--seeds", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uwl: error: uwl {verb} runs the lab's protocols")
    assert "checkout" in err and err.count("\n") == 1


def test_outside_a_checkout_the_users_verbs_are_all_there(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(checkout, "lab_available", lambda: False)
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for verb in ("run", "bench", "sweep", "teach", *checkout.LAB_VERBS):
        assert verb in out
