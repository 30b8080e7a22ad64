"""The teaching session without a server: clicks, the log, replay, resume and statistics."""

from __future__ import annotations

import itertools
import json
import warnings
from collections.abc import Callable
from pathlib import Path

import pytest

from uwl.cli.commands import main
from uwl.errors import UwlInputError
from uwl.learner import Learner
from uwl.teach import TeachingSession, feedback_stats, replay
from uwl.teach.session import CHECKPOINT_NAME, LOG_NAME, read_log, same_state


def ticking() -> Callable[[], float]:
    """A clock that says 0, 1, 2, ... seconds, one second a call."""
    counter = itertools.count()
    return lambda: float(next(counter))


def taught(folder: Path, walks: int = 2, steps: int = 10) -> TeachingSession:
    """A session of ``walks`` walks: a reward on each walk's 2nd step, a penalty on its 5th."""
    s = TeachingSession(folder, reference="one-peak", walk_steps=steps, seed=4, clock=ticking())
    for _ in range(walks):
        s.begin_walk()
        t = 0
        while s.tick():
            t += 1
            if t == 2:
                s.click(1)
            elif t == 5:
                s.click(-1)
    return s


def test_a_comment_is_logged_with_its_step_and_time(tmp_path: Path) -> None:
    s = TeachingSession(tmp_path, walk_steps=5, clock=ticking())  # t0 = 0
    s.begin_walk()  # clock 1
    s.tick()
    s.tick()  # the pending move is learner step 1
    assert s.click(-1) == 1  # clock 2
    lines = [json.loads(x) for x in (tmp_path / LOG_NAME).read_text().splitlines()]
    assert lines[-1] == {"event": "feedback", "walk": 1, "step": 1, "value": -1, "t": 2.0}
    assert [e["event"] for e in lines] == ["session", "walk", "feedback"]


@pytest.mark.parametrize("value", [0, 2, -2, True, "1", 0.5, None])
def test_a_bad_comment_is_refused_and_changes_nothing(tmp_path: Path, value: object) -> None:
    s = TeachingSession(tmp_path, walk_steps=5)
    s.begin_walk()
    s.tick()
    before = (tmp_path / LOG_NAME).read_bytes()
    with pytest.raises(UwlInputError, match="1 \\(reward\\) or -1"):
        s.click(value)  # type: ignore[arg-type]
    assert (tmp_path / LOG_NAME).read_bytes() == before
    assert s.pending is not None and s.pending.feedback == 0


def test_one_comment_per_step_and_none_before_a_move(tmp_path: Path) -> None:
    s = TeachingSession(tmp_path, walk_steps=5)
    s.begin_walk()
    with pytest.raises(UwlInputError, match="no move to comment on"):
        s.click(1)
    s.tick()
    s.click(1)
    with pytest.raises(UwlInputError, match="step 0 already has a comment"):
        s.click(-1)
    assert [e["value"] for e in s.events if e["event"] == "feedback"] == [1]


def test_a_penalty_turns_the_robot_away_from_the_move(tmp_path: Path) -> None:
    s = TeachingSession(tmp_path, walk_steps=30, seed=3)
    s.begin_walk()
    for _ in range(6):
        s.tick()
    move = s.pending
    assert move is not None
    along = move.y @ move.y
    assert s.learner.output(move.x[None])[0] @ move.y == pytest.approx(along)  # no probe yet
    s.click(-1)
    for _ in range(5):
        s.tick()
    # rule 6-4: the target undoes the move, so the output along the move falls from 1
    assert s.learner.output(move.x[None])[0] @ move.y / along < 0.25


def test_statistics_per_100_steps(tmp_path: Path) -> None:
    s = taught(tmp_path, walks=2, steps=10)
    stats = feedback_stats(s.events)
    assert (stats.steps, stats.rewarding, stats.penalising) == (20, 2, 2)
    assert stats.per_100() == {"comments": 20.0, "rewarding": 10.0, "penalising": 10.0}


def test_the_log_replays_to_the_identical_checkpoint(tmp_path: Path) -> None:
    s = taught(tmp_path / "live", walks=3, steps=12)
    again = replay(read_log(tmp_path / "live" / LOG_NAME), tmp_path / "replayed")
    assert again.learner.step == s.learner.step == 36
    assert same_state(again.learner, s.learner)
    again.learner.save(tmp_path / "replayed.npz")
    assert ((tmp_path / "replayed.npz").read_bytes()
            == (tmp_path / "live" / CHECKPOINT_NAME).read_bytes())


def test_replay_is_sensitive_to_one_comment(tmp_path: Path) -> None:
    s = taught(tmp_path / "live", walks=1, steps=12)
    events = read_log(tmp_path / "live" / LOG_NAME)
    flipped = [dict(e, value=-e["value"]) if e["event"] == "feedback" else e for e in events]
    assert not same_state(replay(flipped, tmp_path / "other").learner, s.learner)


def test_resume_drops_an_unended_walk_and_goes_on(tmp_path: Path) -> None:
    s = taught(tmp_path, walks=2, steps=10)
    s.begin_walk()
    s.tick()
    s.click(1)  # walk 3 is never ended: the page was closed
    r = TeachingSession.resume(tmp_path / LOG_NAME)
    assert r.walk == 2 and r.learner.step == 20
    assert same_state(r.learner, Learner.load(tmp_path / CHECKPOINT_NAME, r.plant))
    assert max(e.get("walk", 0) for e in read_log(tmp_path / LOG_NAME)) == 2
    r.begin_walk()
    while r.tick():
        pass
    assert r.learner.step == 30 and read_log(tmp_path / LOG_NAME)[-1]["event"] == "end_walk"


def test_resume_refuses_a_checkpoint_from_another_session(tmp_path: Path) -> None:
    taught(tmp_path / "a", walks=1)
    taught(tmp_path / "b", walks=2)
    (tmp_path / "a" / CHECKPOINT_NAME).write_bytes((tmp_path / "b" / CHECKPOINT_NAME).read_bytes())
    with pytest.raises(UwlInputError, match="disagrees"):
        TeachingSession.resume(tmp_path / "a" / LOG_NAME)


def test_a_second_session_in_the_same_folder_is_refused(tmp_path: Path) -> None:
    TeachingSession(tmp_path)
    with pytest.raises(UwlInputError, match="exists: resume"):
        TeachingSession(tmp_path)


def test_the_pioneer_plant_teaches_and_replays(tmp_path: Path) -> None:
    s = TeachingSession(tmp_path, plant="pioneer", reference="one-peak", walk_steps=6, seed=2)
    s.begin_walk()
    s.tick()
    s.click(-1)
    while s.tick():
        pass
    again = replay(read_log(tmp_path / LOG_NAME), tmp_path / "again")
    assert same_state(again.learner, s.learner)


def test_the_report_writes_statistics_and_figures(tmp_path: Path) -> None:
    from uwl.teach.report import write_report

    s = taught(tmp_path, walks=2, steps=10)
    summary = write_report(s)
    assert summary["stats"]["per_100"]["comments"] == 20.0
    assert summary["stats"]["thesis_per_100"] == {"comments": 8.4, "rewarding": 2.4,
                                                  "penalising": 6.0}
    assert len(summary["walks"]) == 2
    for name in summary["figures"]:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# -- the server's message handling, without a server ---------------------------------------------
def test_the_page_messages_are_checked(tmp_path: Path) -> None:
    pytest.importorskip("starlette", reason="the teaching page needs uwl's 'teach' extra")
    from uwl.teach.app import Live, parse_message

    live = Live(TeachingSession(tmp_path, walk_steps=5))
    live.step()
    before = live.session.learner.clone()
    bad = ["{not json", "[1, 2]", '{"value": 1}', "x" * 2000]
    for text in bad:
        with pytest.raises(UwlInputError):
            parse_message(text)
    for message in [{"type": "pace", "value": 1e9}, {"type": "pace", "value": "fast"},
                    {"type": "click", "value": 7}, {"type": "jump"}]:
        with pytest.raises(UwlInputError):
            live.handle(message)
    assert live.pace == 2.0 and live.session.pending is not None
    assert live.session.pending.feedback == 0
    assert same_state(live.session.learner, before)
    assert live.handle({"type": "click", "value": 1}) == {"type": "ack", "step": 0, "value": 1}
    live.handle({"type": "pace", "value": 8})
    assert live.pace == 8.0


# -- the command line -----------------------------------------------------------------------------
@pytest.mark.parametrize("argv, expected", [
    (["teach"], "give a reference PREFERENCE, --blank or --resume"),
    (["teach", "one-peak", "--pace", "100"], "pace 100.0"),
    (["teach", "no-such-preference"], "no-such-preference"),
    (["teach", "one-peak", "--port", "70000"], "a port is in"),
    (["teach", "--resume", "missing.jsonl"], "cannot read the session log"),
])
def test_teach_checks_its_arguments_first(argv: list[str], expected: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("starlette", reason="uwl teach needs uwl's 'teach' extra")
    assert main([*argv, *([] if "--resume" in argv else ["--out", str(tmp_path / "s")])]) == 2
    assert expected in capsys.readouterr().err


def test_the_server_answers_bad_messages_and_a_flood_with_errors(tmp_path: Path) -> None:
    pytest.importorskip("starlette", reason="the teaching page needs uwl's 'teach' extra")
    pytest.importorskip("httpx", reason="starlette's test client needs httpx")
    with warnings.catch_warnings():  # its import warns that it will move to httpx2
        warnings.simplefilter("ignore")
        from starlette.testclient import TestClient

    from uwl.teach.app import FLOOD_LIMIT, Live, create_app

    live = Live(TeachingSession(tmp_path, walk_steps=5))
    live.step()
    logged = (tmp_path / LOG_NAME).read_bytes()
    with TestClient(create_app(live)) as client:
        assert "Teach the robot" in client.get("/").text
        assert client.get("/figures/learner.npz").status_code == 404
        with client.websocket_connect("/ws") as ws:
            assert ws.receive_json()["type"] == "hello"
            assert ws.receive_json()["paused"] is True
            ws.send_text("{oops")
            assert "not JSON" in ws.receive_json()["message"]
            errors = 0
            for _ in range(FLOOD_LIMIT + 5):
                ws.send_text('{"type": "pace", "value": -1}')
                errors += "messages in a second" in ws.receive_json()["message"]
            assert errors >= 1
    assert (tmp_path / LOG_NAME).read_bytes() == logged
    assert live.pace == 2.0 and live.session.learner.step == 0
