"""The teaching page end to end, in headless Chromium: clicks reach the learner and replay.

A session is served on a free port of 127.0.0.1; the page is opened, played, paused,
rewarded and penalised by mouse and key, sent malformed messages and a flood (whose
warning must go once it has passed), and ended with "Satisfied"; the console must stay
clear of errors and every file the page asks for must be served. Screenshots during and
after the session go to ``UWL_SCREENSHOTS`` (a temporary folder unless given).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from uwl.learner import Learner
from uwl.teach.session import (
    CHECKPOINT_NAME,
    LOG_NAME,
    TeachingSession,
    read_log,
    replay,
    same_state,
)

pytestmark = pytest.mark.docs
pytest.importorskip("starlette", reason="the teaching page needs uwl's 'teach' extra")


def shots(tmp_path: Path) -> Path:
    folder = Path(os.environ.get("UWL_SCREENSHOTS", tmp_path / "shots"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def run_on(page: Any, steps: int) -> None:
    """Play until the learner has taken ``steps`` more steps, then pause."""
    start = int(page.evaluate("document.body.dataset.learnerStep"))
    page.click("#play")
    page.wait_for_function(f"Number(document.body.dataset.learnerStep) >= {start + steps}",
                           timeout=10_000)
    page.click("#play")
    page.wait_for_function("document.body.dataset.paused === 'true'", timeout=5_000)


def test_a_person_teaches_in_the_browser(browser: Any, tmp_path: Path) -> None:
    from uwl.teach.app import Live
    from uwl.teach.serve import running

    session = TeachingSession(tmp_path / "session", reference="one-peak", walk_steps=40, seed=3)
    live = Live(session, pace=20.0)
    out = shots(tmp_path)
    with running(live) as url:
        page = browser.new_page(viewport={"width": 1100, "height": 900})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        missing: list[str] = []  # a file the page asks for that is not served (a favicon)
        page.on("response", lambda r: missing.append(r.url) if r.status >= 400 else None)
        page.goto(url)
        page.wait_for_function("document.body.dataset.paused === 'true'", timeout=5_000)
        page.check("#show-trace")
        run_on(page, 6)

        # a penalty by left click on the move just made
        move = session.pending
        assert move is not None
        along = float(move.y @ move.y)
        page.click("#map", button="left")
        page.wait_for_selector("#last:has-text('penalised step')", timeout=5_000)
        assert move.feedback == -1
        # a second comment on the same step is refused, on the page
        page.click("#map", button="right")
        page.wait_for_selector("#error:has-text('already has a comment')", timeout=5_000)
        assert move.feedback == -1

        # malformed messages and a flood change nothing, and say so on the page
        meta, arrays = session.learner.state_dict()
        logged = (session.folder / LOG_NAME).read_bytes()
        page.evaluate("window.uwlSendRaw('{not json')")
        page.wait_for_selector("#error:has-text('not JSON')", timeout=5_000)
        page.evaluate("window.uwlSendRaw(JSON.stringify({type: 'pace', value: 1e9}))")
        page.wait_for_selector("#error:has-text('pace 1000000000')", timeout=5_000)
        page.evaluate("for (let i = 0; i < 60; i++) window.uwlSendRaw("
                      "JSON.stringify({type: 'click', value: 1}))")
        page.wait_for_selector("#error:has-text('messages in a second')", timeout=5_000)
        assert (session.folder / LOG_NAME).read_bytes() == logged
        after_meta, after_arrays = session.learner.state_dict()
        assert after_meta == meta
        assert all(np.array_equal(arrays[k], after_arrays[k]) for k in arrays)
        assert live.pace == 20.0

        # the robot's behaviour changes accordingly: away from the penalised move (6-4)
        # the flood's warning goes once its second has passed without another message
        page.wait_for_function("document.getElementById('error').textContent === ''",
                               timeout=5_000)
        run_on(page, 5)
        assert session.learner.output(move.x[None])[0] @ move.y / along < 0.25

        # a reward by right click, then a penalty by key
        rewarded = session.pending
        assert rewarded is not None
        page.click("#map", button="right")
        page.wait_for_selector("#last:has-text('rewarded step')", timeout=5_000)
        assert rewarded.feedback == 1
        run_on(page, 3)
        memory = session.learner.memory  # 6-3: the rewarded move is its cell's target
        target = memory.target(memory.cell(rewarded.x))
        assert target is not None and np.array_equal(target, rewarded.y)
        page.keyboard.press("p")
        page.wait_for_function(f"document.getElementById('last').textContent === "
                               f"'penalised step {session.learner.step}'", timeout=5_000)
        page.screenshot(path=str(out / "teach-during.png"))

        # a new start, then satisfied: statistics and figures on the page
        page.click("#new-start")
        page.wait_for_function("document.getElementById('walk').textContent === '2'",
                               timeout=5_000)
        run_on(page, 4)
        page.click("#satisfied")
        page.wait_for_selector("#summary:not([hidden]) img", timeout=20_000)
        page.wait_for_function("[...document.querySelectorAll('#figures img')].every("
                               "i => i.complete && i.naturalWidth > 0)", timeout=10_000)
        assert "8.4" in page.inner_text("#stats")
        page.screenshot(path=str(out / "teach-after.png"), full_page=True)
        assert errors == [] and missing == []

    values = [e["value"] for e in session.events if e["event"] == "feedback"]
    assert values == [-1, 1, -1]
    # the replayed log gives the identical checkpoint, byte for byte
    again = replay(read_log(session.folder / LOG_NAME), tmp_path / "replayed")
    assert same_state(again.learner, Learner.load(session.folder / CHECKPOINT_NAME,
                                                  session.plant))
    again.learner.save(tmp_path / "replayed.npz")
    assert ((tmp_path / "replayed.npz").read_bytes()
            == (session.folder / CHECKPOINT_NAME).read_bytes())
