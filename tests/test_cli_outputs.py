"""Every command that writes checks its output path before any work (issue 16): a file where a
folder is expected, a folder under a file, a folder where a file is expected -- one line on
stderr, exit status 1, no traceback, nothing written."""

from __future__ import annotations

import pytest

from wmds.cli import main


def _cases(tmp):
    blocker = tmp / "blocker"  # an existing file
    folder = tmp / "existing-folder"
    return [
        ["run", "--out", str(blocker)],
        ["run", "--out", str(blocker / "sub")],
        ["simulate", "--out", str(blocker)],
        ["surface", "generate", "--seed", "1", "--class", "A", "--length", "10", "--out", str(folder)],
        ["surface", "generate", "--seed", "1", "--class", "A", "--length", "10", "--out", str(blocker / "p.csv")],
        ["scenario", "urban", "--minutes", "1", "--out", str(blocker / "u.csv")],
        ["scenario", "manoeuvre", "coasting", "--out", str(blocker / "c.csv")],
        ["latency", "--quick", "--out", str(folder)],
        ["powertrain", "identify", "--virtual", "--experiment", "acceleration", "--map-out", str(folder)],
        ["acceptable-surface", "--minutes", "1", "--seeds", "1", "--out", str(blocker)],
        ["scaling", "--minutes", "0.5", "--seeds", "1", "--out", str(blocker)],
        ["hexapod", "requirements", "--out", str(blocker)],
        ["vertical", "compare-tyres", "--out", str(blocker / "sub")],
    ]


@pytest.mark.parametrize("k", range(13))
def test_bad_output_path_fails_before_the_work(tmp_path, capsys, k):
    (tmp_path / "blocker").write_text("keep me")
    (tmp_path / "existing-folder").mkdir()
    args = _cases(tmp_path)[k]
    assert main(args) == 1, args
    err = capsys.readouterr().err
    assert "error:" in err and "Traceback" not in err
    assert ("--out" in err or "--map-out" in err), err
    assert len(err.strip().splitlines()) <= 2, err  # one message (rich may wrap it once)
    assert (tmp_path / "blocker").read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocker", "existing-folder"]
    assert not any((tmp_path / "existing-folder").iterdir())


@pytest.mark.parametrize("args", [
    ["run", "--seed", "-1"],
    ["simulate", "--out", "x", "--seed", "-1"],
    ["surface", "generate", "--seed", "-1", "--class", "A", "--length", "10", "--out", "p.csv"],
    ["scenario", "urban", "--seed", "-1", "--out", "u.csv"],
    ["acceptable-surface", "--scenario-seed", "-1"],
    ["hexapod", "requirements", "--seed", "-1"],
    ["energy", "--seed", "-1"],
    ["vertical", "identify", "--virtual", "--seed", "-1"],
])
def test_negative_seed_is_a_usage_error(tmp_path, monkeypatch, capsys, args):
    """A negative seed is refused by the option itself (usage error, exit 2), before any work."""
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "seed" in err.lower()
    assert not list(tmp_path.iterdir())
