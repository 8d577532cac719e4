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
