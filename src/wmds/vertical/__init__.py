"""Vertical dynamics of the tyre-sprung platform (05-vertical.md).

- Model: :class:`VerticalParams` (the three-DoF body on three nonlinear solid tyres with rolling
  reduction, damping and loss of contact), its linearisation (:func:`linear_matrices`,
  :func:`state_space`, :func:`modes`), the accelerations at the driver's head
  (:func:`head_acceleration`).
- Kernel: :func:`body_derivatives` (numba; the derivatives of the body and, with pneumatic tyres,
  the rigid rings (:class:`RingUnit`), :data:`N_DOF` states, for models built on it, such as the
  hexapod's).
- Simulation: :class:`VerticalModel` (stepped model: ``initial_state``/``floor_state``, ``step``,
  ``simulate`` over the floor heights ``h1_m, h2_m, h3_m``), :class:`VerticalState`,
  :class:`VerticalResult`; the array shortcut :func:`simulate_vertical` with :func:`floor_state`.
- Identification: static characteristic fit, PSD natural frequency, Hilbert-envelope damping;
  the step-over-a-bar campaign (:func:`bar_campaign`) with trial synchronisation and decay
  identification.
- Validation against measurements: octave bands (:func:`band_rms`, :func:`compare_bands`), total
  vibration value distributions, simulation on a measured floor (:func:`validate_on_floor`).
"""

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
from wmds.vertical._identify import (
    HilbertDamping,
    StaticFit,
    fit_static_characteristic,
    hilbert_damping,
    natural_frequency_psd,
)
from wmds.vertical._kernels import N_DOF, body_derivatives
from wmds.vertical._model import (
    Mode,
    RingUnit,
    VerticalParams,
    head_acceleration,
    linear_matrices,
    modes,
    horizontal_state_space,
    state_space,
)
from wmds.vertical._simulate import (
    CHANNELS,
    HEIGHTS,
    RATES,
    VerticalModel,
    VerticalResult,
    VerticalState,
    floor_inputs,
    floor_state,
    simulate_vertical,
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

__all__ = [
    # model
    "Mode",
    "VerticalParams",
    "head_acceleration",
    "linear_matrices",
    "modes",
    "horizontal_state_space",
    "state_space",
    # simulation
    "N_DOF",
    "RingUnit",
    "body_derivatives",
    "CHANNELS",
    "HEIGHTS",
    "RATES",
    "VerticalModel",
    "VerticalResult",
    "VerticalState",
    "floor_inputs",
    "floor_state",
    "simulate_vertical",
    # identification
    "Bar",
    "BarCampaign",
    "BarSetup",
    "BarTrials",
    "DecayIdentification",
    "EnvelopeLine",
    "HilbertDamping",
    "SpeedIdentification",
    "StaticFit",
    "bar_campaign",
    "envelope_line",
    "fit_static_characteristic",
    "hilbert_damping",
    "identify_decay",
    "natural_frequency_psd",
    "simulate_bar_trials",
    "synchronise_trials",
    # validation
    "BandComparison",
    "DistributionComparison",
    "TvvDistribution",
    "band_edges",
    "band_rms",
    "compare_bands",
    "compare_distributions",
    "tvv_distribution",
    "validate_on_floor",
]
