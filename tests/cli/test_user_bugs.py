"""What a new user tripped on: an output folder that cannot be made, a binary session log, the
teaching page's help and files, and the labels of ``uwl run``'s figures."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from uwl.analysis import figures
from uwl.cli.commands import build_parser, check_output_file, check_output_folder, main
from uwl.cli.run import run_social, write_run
from uwl.errors import UwlInputError

# a folder no process can make: /proc takes no new entries, even from root
UNMAKEABLE = Path("/proc/uwl-no-such-folder/out")


# -- 1. an output folder that cannot be made or written ------------------------------------------
def _no_work(*args: object, **kwargs: object) -> None:
    raise AssertionError("the work started before --out was checked")


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
@pytest.mark.parametrize("command", [
    ["run", "one-peak", "--walks", "1", "--steps", "5", "--hold", "2"],
    ["pass", "--people", "1", "--meetings", "1"],
    ["bench", "--steps", "10", "--walks", "1"],
])
def test_an_output_folder_that_cannot_be_made_is_refused_before_the_work(
        command: list[str], capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    import lab.reproduce.passing
    import uwl.cli.bench
    import uwl.cli.run

    monkeypatch.setattr(uwl.cli.run, "run_social", _no_work)
    monkeypatch.setattr(lab.reproduce.passing, "corridor_day", _no_work)
    monkeypatch.setattr(uwl.cli.bench, "bench", _no_work)
    out = UNMAKEABLE / "bench.json" if command[0] == "bench" else UNMAKEABLE
    assert main([*command, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uwl: error: --out {out}: ") and err.count("\n") == 1


def test_the_check_leaves_nothing_behind(tmp_path: Path) -> None:
    check_output_folder(tmp_path / "a" / "b" / "c")
    assert list(tmp_path.iterdir()) == []
    existing = tmp_path / "there"
    existing.mkdir()
    check_output_folder(existing)
    check_output_file(existing / "bench.json")
    assert list(existing.iterdir()) == []


def test_a_folder_made_by_the_check_is_removed_when_it_fails(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "file").write_text("")
    with pytest.raises(UwlInputError, match="is a file"):
        check_output_folder(tmp_path / "a" / "file" / "b")
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["a", "file"]


def test_run_keeps_its_results_when_writing_fails_at_the_end(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    import tempfile

    out = tmp_path / "out"
    out.mkdir()
    (out / "results.json").mkdir()  # the folder is writable, the file cannot be written
    fallback = tmp_path / "kept"
    monkeypatch.setattr(tempfile, "mkdtemp", lambda **kwargs: str(fallback.mkdir() or fallback))
    code = main(["run", "one-peak", "--walks", "1", "--steps", "5", "--hold", "2", "--out",
                 str(out), "--no-figures"])
    err = capsys.readouterr().err.splitlines()
    assert code == 1
    assert len(err) == 1 and err[0].startswith(f"uwl: error: --out {out}: ")
    assert str(fallback) in err[0]
    assert json.loads((fallback / "results.json").read_text())["preference"] == "one-peak"
    assert (fallback / "learner.npz").is_file()


# -- 2. a session log that is not text -----------------------------------------------------------
def test_resuming_a_binary_file_says_what_was_expected(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("starlette", reason="uwl teach needs uwl's 'teach' extra")
    log = tmp_path / "learner.npz"
    log.write_bytes(b"PK\x03\x04\x14\x00\x00\x00\x08\x00\xff\xfe\x80\x81")
    assert main(["teach", "--resume", str(log)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uwl: error: {log}: ") and err.count("\n") == 1
    assert "session.jsonl" in err


def test_a_log_line_that_is_not_an_event_is_refused(tmp_path: Path) -> None:
    from uwl.teach.session import read_log

    log = tmp_path / "session.jsonl"
    log.write_text('{"event": "session", "version": 1}\n[1, 2]\n')
    with pytest.raises(UwlInputError, match="not a session log"):
        read_log(log)


# -- 3. uwl teach's default folder ---------------------------------------------------------------
@pytest.mark.parametrize("what, name", [(["corridor"], "corridor"), (["--blank"], "blank")])
def test_teach_writes_the_folder_its_help_names(what: list[str], name: str, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("starlette", reason="uwl teach needs uwl's 'teach' extra")
    from uwl.cli import commands

    parser = build_parser()
    teach = parser._subparsers._group_actions[0].choices["teach"]  # type: ignore[union-attr]
    (help_text,) = [a.help for a in teach._actions if "--out" in a.option_strings]
    named = re.search(r"default (\S+?)[,;)]", help_text or "")
    assert named is not None, help_text
    assert "PREFERENCE" in named[1] and "blank" in (help_text or "")
    monkeypatch.chdir(tmp_path)
    args = parser.parse_args(["teach", *what, "--plant", "pioneer", "--seed", "7"])
    commands._check_teach(args)
    expected = named[1].replace("PREFERENCE", name).replace("PLANT", "pioneer") \
        .replace("SEED", "7")
    assert args.out == Path(expected)


# -- 4. the teaching page: every file it asks for, and a flood's warning that clears ------------
def _client(folder: Path) -> Any:
    """A Starlette test client of a teaching session in ``folder``."""
    pytest.importorskip("starlette", reason="the teaching page needs uwl's 'teach' extra")
    pytest.importorskip("httpx", reason="starlette's test client needs httpx")
    with warnings.catch_warnings():  # its import warns that it will move to httpx2
        warnings.simplefilter("ignore")
        from starlette.testclient import TestClient

    from uwl.teach.app import Live, create_app
    from uwl.teach.session import TeachingSession

    return TestClient(create_app(Live(TeachingSession(folder, walk_steps=5))))


def test_the_app_serves_every_file_the_page_asks_for(tmp_path: Path) -> None:
    with _client(tmp_path) as client:
        page = client.get("/").text
        asked = re.findall(r'(?:src|href)="([^"]+)"', page)
        assert "/static/teach.js" in asked
        for url in asked:
            if not url.startswith("data:"):
                assert client.get(url).status_code == 200, url
        # without an icon of its own, a browser asks for /favicon.ico, which is not served
        assert re.search(r'<link rel="icon" href="data:', page), "the page names no icon"


def test_the_flood_warning_says_when_it_clears(tmp_path: Path) -> None:
    from uwl.teach.app import FLOOD_LIMIT, FLOOD_WINDOW_S

    with _client(tmp_path) as client, client.websocket_connect("/ws") as ws:
        ws.receive_json(), ws.receive_json()  # hello, state
        replies = []
        for _ in range(FLOOD_LIMIT + 2):
            ws.send_text('{"type": "pause"}')
            replies.append(ws.receive_json())
        floods = [r for r in replies if r["type"] == "error"]
        assert len(floods) == 2 and all(r["clear_after_s"] == FLOOD_WINDOW_S for r in floods)


# teach.js in Node, with the page's elements, its socket and its clock stubbed
PAGE_IN_NODE = r"""
const vm = require("vm"), fs = require("fs");
const els = {}, timers = new Map(), sockets = [];
let now = 0, ids = 0;
const el = (id) => els[id] ??= {textContent: "", checked: false, hidden: true, dataset: {},
  addEventListener() {}, getContext: () => new Proxy({}, {get: () => () => {}})};
class WebSocket { static OPEN = 1; readyState = 1; constructor() { sockets.push(this); } send() {} }
const page = {document: {getElementById: el, addEventListener() {}, body: {dataset: {}}},
  window: {}, location: {host: "test"}, WebSocket, JSON, Math, Date,
  setTimeout: (f, ms) => { timers.set(++ids, [now + ms, f]); return ids; },
  clearTimeout: (id) => timers.delete(id)};
vm.runInNewContext(fs.readFileSync(process.argv[2], "utf8"), page);
const wait = (ms) => {
  now += ms;
  for (const [id, [at, f]] of [...timers]) if (at <= now) { timers.delete(id); f(); }
};
const say = (m) => sockets[0].onmessage({data: JSON.stringify(m)});
const flood = {type: "error", message: "more than 30 messages in a second", clear_after_s: 1};
const seen = [];
say(flood); wait(600); say(flood); wait(600); seen.push(el("error").textContent);
wait(500); seen.push(el("error").textContent);
say({type: "error", message: "not JSON"}); wait(5000); seen.push(el("error").textContent);
say(flood); say({type: "error", message: "not JSON"}); wait(2000);
seen.push(el("error").textContent);
console.log(JSON.stringify(seen));
"""


@pytest.mark.skipif(shutil.which("node") is None, reason="needs Node.js to run teach.js")
def test_the_page_takes_the_flood_warning_down_once_it_has_passed(tmp_path: Path) -> None:
    from uwl.teach.app import STATIC

    harness = tmp_path / "page.js"
    harness.write_text(PAGE_IN_NODE)
    node = subprocess.run(["node", str(harness), str(STATIC / "teach.js")],
                          capture_output=True, text=True, timeout=60, check=True)
    during, after, other, other_after_flood = json.loads(node.stdout)
    assert during.startswith("more than 30")  # each refused message holds it a second more
    assert after == ""  # a second after the last, the rate is back under the limit
    assert other == "not JSON" and other_after_flood == "not JSON"  # other errors stay


# -- 5. the figures' units, notes and legends ----------------------------------------------------
@pytest.fixture(scope="module")
def drawn(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, Figure]]:
    """``uwl run``'s figures on one-peak and the corridor, kept instead of written."""
    kept: dict[str, dict[str, Figure]] = {}
    with pytest.MonkeyPatch.context() as mp:
        for pref in ("one-peak", "corridor"):
            mine: dict[str, Figure] = {}

            def keep(fig: Figure, path: str | Path, dpi: float = figures.DPI,
                     mine: dict[str, Figure] = mine) -> Path:
                mine[Path(path).name] = fig
                return Path(path)

            mp.setattr(figures, "save_figure", keep)
            outcome = run_social(pref, walks=5, steps=12, hold=4, seed=0, show_progress=False)
            write_run(outcome, tmp_path_factory.mktemp(pref))
            kept[pref] = mine
    return kept


def test_the_output_axis_of_the_measurements_has_the_plants_unit(
        drawn: dict[str, dict[str, Figure]]) -> None:
    for name in ("measurements.png", "measurements_first.png"):
        assert drawn["one-peak"][name].axes[0].get_ylabel() == "(a) output $y$ (mm)"


def test_the_measurements_say_the_reward_drops_at_each_walks_start(
        drawn: dict[str, dict[str, Figure]]) -> None:
    reward = drawn["one-peak"]["measurements.png"].axes[1]
    note = " ".join([reward.get_title(loc="left"), *(t.get_text() for t in reward.texts)])
    assert "walk" in note and "0" in note and "start" in note


def _region_artists(fig: Figure) -> tuple[list[str], list[Rectangle]]:
    ax = fig.axes[0]
    legends = [*fig.legends, *([ax.get_legend()] if ax.get_legend() else [])]
    names = [t.get_text() for legend in legends for t in legend.get_texts()]
    hatched = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_hatch()]
    return names, hatched


@pytest.mark.parametrize("name", ["walks.png", "output_surface.png"])
def test_the_corridors_wall_is_named_and_its_far_side_drawn_apart(
        name: str, drawn: dict[str, dict[str, Figure]]) -> None:
    fig = drawn["corridor"][name]
    names, hatched = _region_artists(fig)
    assert any(n.startswith("wall") for n in names), names
    assert "not reachable" in names
    # the lower peak lies under the hatching, the upper one in the clear
    assert len(hatched) == 1
    _, y = hatched[0].get_xy()
    # the wall is the corridor's midline, y = 0 (the robot stops 1 mm short of it)
    assert y == -1500.0 and y + hatched[0].get_height() == pytest.approx(0.0, abs=1.5)
    assert hatched[0].get_facecolor()[3] > 0  # it lightens the peak, not only hatches it
    assert "not reachable" in [t.get_text() for t in fig.axes[0].texts]
    walls = [line for line in fig.axes[0].lines if line.get_linestyle() == "--"
             and np.allclose(line.get_ydata(), 0.0, atol=1.5)]
    assert len(walls) == 1 and sorted(walls[0].get_xdata()) == [-1500.0, 1500.0]


def test_one_peak_has_no_wall_and_nothing_unreachable(
        drawn: dict[str, dict[str, Figure]]) -> None:
    names, hatched = _region_artists(drawn["one-peak"]["walks.png"])
    assert not any(n.startswith("wall") for n in names) and not hatched
