"""The HTML report's rendering: verdicts are plain text (escaped) with `code` spans, paragraphs
are trusted HTML, and the table of contents resolves."""

from __future__ import annotations

import re

from wmds.report import Section, Table, render_html


def test_verdicts_are_escaped_with_code_spans():
    html = render_html("t", [Section("A", verdict="run `wmds energy --scale 1` <b>now</b> & then",
                                     paragraphs=["<code>trusted</code>"],
                                     tables=[Table("c", ["h"], [["<x>"]])])], {})
    assert "<code>wmds energy --scale 1</code>" in html
    assert "&lt;b&gt;now&lt;/b&gt; &amp; then" in html and "<b>now</b>" not in html
    assert "<p><code>trusted</code></p>" in html
    assert "<td>&lt;x&gt;</td>" in html
    # an odd number of backticks is left as it is
    assert "a ` b" in render_html("t", [Section("B", verdict="a ` b")], {})


def test_table_of_contents_resolves():
    html = render_html("t", [Section("A"), Section("B"), Section("C")], {})
    anchors = re.findall(r"href='#(s\d+)'", html)
    assert anchors == ["s0", "s1", "s2"]
    assert all(f"id='{a}'" in html for a in anchors)


def test_version(capsys):
    from wmds import __version__
    from wmds.cli import main

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"wmds {__version__}"


def test_progress_without_a_terminal_writes_log_lines():
    """Output to a file or a CI log: one line per new step (a rich bar would print nothing there),
    not one per update, a final line, and nothing when disabled."""
    import io

    from wmds._progress import StudyProgress

    buf = io.StringIO()
    with StudyProgress("study", stream=buf) as p:
        p.update("step one", 0.25)
        p.update("step one", 0.3)
        p.update("step two", 0.5)
    lines = buf.getvalue().splitlines()
    assert len(lines) == 4
    assert lines[0].endswith("] study") and "25 %" in lines[1] and lines[1].endswith("step one")
    assert lines[2].endswith("step two") and lines[3].endswith("study: done") and "100 %" in lines[3]
    quiet = io.StringIO()
    with StudyProgress("study", stream=quiet, enabled=False) as p:
        p.update("step", 0.5)
    assert quiet.getvalue() == ""


def test_help_texts_cite_only_shipped_docs():
    """Every command's and option's help refers to files in docs/ (the spec is not shipped)."""
    import re
    from pathlib import Path

    import typer

    from wmds.cli import app

    root = Path(__file__).resolve().parents[1]
    texts = []

    def walk(cmd):
        texts.append(cmd.help or "")
        texts.extend(getattr(p, "help", None) or "" for p in cmd.params)
        for sub in getattr(cmd, "commands", {}).values():
            walk(sub)

    walk(typer.main.get_command(app))
    assert len(texts) > 100
    for t in texts:
        assert not re.search(r"\b\d\d-[a-z-]+\.md", t), t
        for ref in re.findall(r"docs/[\w.-]+\.md", t):
            assert (root / ref).is_file(), ref
