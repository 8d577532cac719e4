"""Self-contained HTML report: sections with text, tables and embedded PNG figures."""

from __future__ import annotations

import base64
import html
import io
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from wmds._io import atomic_write_text


@dataclass
class Table:
    """A small table: caption, header row and body rows (already formatted strings)."""

    caption: str
    header: list[str]
    rows: list[list[str]]


@dataclass
class Figure:
    """A figure as base64-encoded PNG with its caption."""

    caption: str
    png_base64: str


@dataclass
class Section:
    """One report section (one capability): paragraphs, tables and figures in that order."""

    title: str
    paragraphs: list[str] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    verdict: str | None = None


def figure_from_matplotlib(fig, caption: str) -> Figure:
    """Render a matplotlib figure to an embedded PNG and close it."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return Figure(caption, base64.b64encode(buf.getvalue()).decode("ascii"))


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #345;padding-bottom:.2em}h2{color:#234;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:1em 0;font-size:.92em}td,th{border:1px solid #bbb;padding:.25em .6em;
text-align:left}th{background:#eef2f6}caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
figure{margin:1.2em 0}figure img{max-width:100%}figcaption{font-size:.9em;color:#444}
.verdict{background:#f3f7ee;border-left:4px solid #6a4;padding:.5em 1em}.meta{color:#666;font-size:.88em}
nav ul{columns:2}
"""


def _code_spans(text: str) -> str:
    """``a `b` c`` -> ``a <code>b</code> c`` (in escaped text)."""
    parts = text.split("`")
    return "".join(p if i % 2 == 0 else f"<code>{p}</code>" for i, p in enumerate(parts)) if len(parts) % 2 else text


def render_html(title: str, sections: list[Section], meta: dict[str, str]) -> str:
    """The whole report as one HTML string (figures inline, no external files)."""
    esc = html.escape
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>{esc(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{esc(title)}</h1>",
        "<p class='meta'>" + " &middot; ".join(f"{esc(k)}: {esc(v)}" for k, v in meta.items()) + "</p>",
        "<nav><ul>" + "".join(f"<li><a href='#s{i}'>{esc(s.title)}</a></li>" for i, s in enumerate(sections))
        + "</ul></nav>",
    ]
    for i, sec in enumerate(sections):
        parts.append(f"<h2 id='s{i}'>{esc(sec.title)}</h2>")
        if sec.verdict:  # plain text; `...` becomes code
            parts.append("<p class='verdict'>" + _code_spans(esc(sec.verdict)) + "</p>")
        parts.extend(f"<p>{p}</p>" for p in sec.paragraphs)  # paragraphs are trusted HTML
        for tab in sec.tables:
            head = "".join(f"<th>{esc(h)}</th>" for h in tab.header)
            body = "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in row) + "</tr>" for row in tab.rows)
            parts.append(f"<table><caption>{esc(tab.caption)}</caption><tr>{head}</tr>{body}</table>")
        for fig in sec.figures:
            parts.append(
                f"<figure><img alt='{esc(fig.caption)}' src='data:image/png;base64,{fig.png_base64}'>"
                f"<figcaption>{esc(fig.caption)}</figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts)


def write_report(path: str | Path, title: str, sections: list[Section], meta: dict[str, str] | None = None) -> Path:
    """Write the report atomically; ``meta`` adds lines under the title (a timestamp is added)."""
    meta = dict(meta or {})
    meta.setdefault("generated", datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))
    return atomic_write_text(path, render_html(title, sections, meta))
