"""Figures and the self-contained HTML report; ``run_main_job`` is what ``wmds run`` does."""

from wmds.report._figures import acceptable_roughness_vs_scale, tyre_comparison_figure
from wmds.report._figures_scaling import scaling_figure, write_scaling_figure
from wmds.report._html import Figure, Section, Table, figure_from_matplotlib, render_html, write_report
from wmds.report._main_job import ASPHALT_DEPTH_GAUGE_M, run_main_job
from wmds.report._summary import (
    MainJobAcceptable,
    MainJobDepthGauge,
    MainJobEnergy,
    MainJobFloor,
    MainJobHorizontal,
    MainJobLatency,
    MainJobPerception,
    MainJobSummary,
    MainJobTyre,
    MainJobTyres,
    MainJobVertical,
)

__all__ = [
    # the main job and its summary.json
    "ASPHALT_DEPTH_GAUGE_M",
    "run_main_job",
    "MainJobAcceptable",
    "MainJobDepthGauge",
    "MainJobEnergy",
    "MainJobFloor",
    "MainJobHorizontal",
    "MainJobLatency",
    "MainJobPerception",
    "MainJobSummary",
    "MainJobTyre",
    "MainJobTyres",
    "MainJobVertical",
    # the HTML report
    "Figure",
    "Section",
    "Table",
    "figure_from_matplotlib",
    "render_html",
    "write_report",
    # study figures drawn for the CLI
    "acceptable_roughness_vs_scale",
    "tyre_comparison_figure",
    "scaling_figure",
    "write_scaling_figure",
]
