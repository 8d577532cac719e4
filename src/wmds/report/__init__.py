"""Figures and the self-contained HTML report; ``run_main_job`` is what ``wmds run`` does."""

from wmds.report._html import Figure, Section, Table, figure_from_matplotlib, render_html, write_report
from wmds.report._main_job import ASPHALT_DEPTH_GAUGE_M, run_main_job

__all__ = [
    "ASPHALT_DEPTH_GAUGE_M",
    "Figure",
    "Section",
    "Table",
    "figure_from_matplotlib",
    "render_html",
    "run_main_job",
    "write_report",
]
