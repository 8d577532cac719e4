"""Vertical dynamics of the tyre-sprung platform (05-vertical.md): the three-DoF body on three
nonlinear solid tyres with rolling reduction, damping and loss of contact; its linearisation
(matrices, state space, modes); time-domain simulation; accelerations at the driver's head."""

from wmds.vertical._identify import (
    HilbertDamping,
    StaticFit,
    fit_static_characteristic,
    hilbert_damping,
    natural_frequency_psd,
)
from wmds.vertical._model import (
    Mode,
    VerticalParams,
    head_acceleration,
    linear_matrices,
    modes,
    state_space,
)
from wmds.vertical._simulate import CHANNELS, VerticalModel, VerticalResult, floor_state, simulate_vertical

__all__ = [
    "CHANNELS",
    "HilbertDamping",
    "StaticFit",
    "fit_static_characteristic",
    "floor_state",
    "hilbert_damping",
    "natural_frequency_psd",
    "Mode",
    "VerticalModel",
    "VerticalParams",
    "VerticalResult",
    "head_acceleration",
    "linear_matrices",
    "modes",
    "simulate_vertical",
    "state_space",
]

# identification campaign and validation (issue 4, part 3; docs/vertical-identification.md)
from wmds.vertical._campaign import (
    Bar,
    BarCampaign,
    BarSetup,
    BarTrials,
    DecayIdentification,
    EnvelopeLine,
    SpeedIdentification,
    bar_campaign,
    envelope_line,
    identify_decay,
    simulate_bar_trials,
    synchronise_trials,
)
from wmds.vertical._validate import (
    BandComparison,
    DistributionComparison,
    TvvDistribution,
    band_edges,
    band_rms,
    compare_bands,
    compare_distributions,
    tvv_distribution,
    validate_on_floor,
)

__all__ += [
    "Bar", "BarCampaign", "BarSetup", "BarTrials", "DecayIdentification", "EnvelopeLine",
    "SpeedIdentification", "bar_campaign", "envelope_line", "identify_decay", "simulate_bar_trials",
    "synchronise_trials", "BandComparison", "DistributionComparison", "TvvDistribution", "band_edges",
    "band_rms", "compare_bands", "compare_distributions", "tvv_distribution", "validate_on_floor",
]
