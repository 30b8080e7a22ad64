"""What a new user tripped on: an output folder that cannot be made, a binary session log, the
teaching page's help and files, and the labels of ``uwl run``'s figures."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from uwl.errors import UwlInputError
from uwl.lab.cli import build_parser, check_output_file, check_output_folder, main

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
    import uwl.lab.bench
    import uwl.lab.reproduce.passing
    import uwl.lab.run

    monkeypatch.setattr(uwl.lab.run, "run_social", _no_work)
    monkeypatch.setattr(uwl.lab.reproduce.passing, "corridor_day", _no_work)
    monkeypatch.setattr(uwl.lab.bench, "bench", _no_work)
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
    from uwl.lab.teach.session import read_log

    log = tmp_path / "session.jsonl"
    log.write_text('{"event": "session", "version": 1}\n[1, 2]\n')
    with pytest.raises(UwlInputError, match="not a session log"):
        read_log(log)


# -- 3. uwl teach's default folder ---------------------------------------------------------------
@pytest.mark.parametrize("what, name", [(["corridor"], "corridor"), (["--blank"], "blank")])
def test_teach_writes_the_folder_its_help_names(what: list[str], name: str, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("starlette", reason="uwl teach needs uwl's 'teach' extra")
    from uwl.lab import cli

    parser = build_parser()
    teach = parser._subparsers._group_actions[0].choices["teach"]  # type: ignore[union-attr]
    (help_text,) = [a.help for a in teach._actions if "--out" in a.option_strings]
    named = re.search(r"default (\S+?)[,;)]", help_text or "")
    assert named is not None, help_text
    assert "PREFERENCE" in named[1] and "blank" in (help_text or "")
    monkeypatch.chdir(tmp_path)
    args = parser.parse_args(["teach", *what, "--plant", "pioneer", "--seed", "7"])
    cli._check_teach(args)
    expected = named[1].replace("PREFERENCE", name).replace("PLANT", "pioneer") \
        .replace("SEED", "7")
    assert args.out == Path(expected)
