"""The typed summary of the main job (``summary.json`` of ``wmds run``, docs/report.md)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from wmds._results import Result, json_field
from wmds.design import PerceptionThresholds
from wmds.latency import LatencyVerdict
from wmds.studies import AsphaltComparison, ExceedanceSummary, RequirementRow


@dataclass(frozen=True)
class MainJobFloor(Result):
    """The default floor and what its generated realisation shows.

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
        Specified Phi_h(1 rad/m).
    waviness : float
        Specified waviness w.
    iso8608_class : str
        Class of the specified spectrum.
    seed : int
        Seed of the generated floor.
    estimated_roughness_coefficient_m3 : float, m^3
        Median over the straight cuts of the estimated roughness.
    estimated_waviness : float
        Estimated waviness.
    estimated_iso8608_class : str
        Class of the estimate (w = 2).
    cut_roughness_coefficients_m3 : tuple of float, m^3
        Estimate of each cut.
    cut_directions_deg : tuple of float, deg
        Direction of each cut.
    depth_gauge_4m_mean_m, depth_gauge_4m_p95_m, depth_gauge_4m_max_m : float, m
        Chord depth gauge over 4 m of the windows along the cuts: mean, 95 % quantile, maximum.
    depth_gauge_4m_predicted_mean_m : float, m
        The depth-gauge relation's mean for the specified floor.
    """

    roughness_coefficient_m3: float
    waviness: float
    iso8608_class: str
    seed: int
    estimated_roughness_coefficient_m3: float
    estimated_waviness: float
    estimated_iso8608_class: str
    cut_roughness_coefficients_m3: tuple[float, ...]
    cut_directions_deg: tuple[float, ...]
    depth_gauge_4m_mean_m: float
    depth_gauge_4m_p95_m: float
    depth_gauge_4m_max_m: float
    depth_gauge_4m_predicted_mean_m: float


@dataclass(frozen=True)
class MainJobDepthGauge(Result):
    """The Monte-Carlo depth-gauge relation and what asphalt means by it.

    Attributes
    ----------
    relation : wmds.surface.DepthGaugeRelation
        The relation; its ``to_dict()`` keys (``coefficient``, ``exponent``, their confidence
        bounds, ...) come first in the JSON, at top level.
    asphalt_depth_gauge_m : float, m
        Depth gauge over 4 m of good asphalt.
    asphalt_roughness_coefficient_m3 : float, m^3
        The roughness whose mean depth gauge that is.
    """

    relation: Any = json_field(flatten=True)
    asphalt_depth_gauge_m: float
    asphalt_roughness_coefficient_m3: float


@dataclass(frozen=True)
class MainJobHorizontal(Result):
    """The urban drive of the report: :class:`wmds.studies.HorizontalSummary` without
    ``design`` (same names and units), and the drive.

    Attributes
    ----------
    scale ... threshold_violations
        The fields of :class:`wmds.studies.HorizontalSummary` but ``design`` (same names and
        units).
    minutes : float, min
        Length of the urban parcours.
    seed : int
        Its seed.
    """

    scale: float
    duration_s: float
    dt_s: float
    wall_time_s: float
    realtime_factor: float
    tracking_rms_mps2: float
    mca_tracking_rms_mps2: float
    max_speed_mps: float
    max_distance_from_origin_m: float
    max_friction_utilisation: float
    left_driving_area: bool
    beyond_friction_s: float
    lift_off_s: float
    max_position_error_m: float
    max_tilt_rad: float
    threshold_violations: Mapping[str, Any]
    minutes: float
    seed: int


@dataclass(frozen=True)
class MainJobAcceptable(Result):
    """The report's quick acceptable-floor estimate (fields of :class:`wmds.studies.AcceptableSurface`).

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
        Acceptable roughness, median over the seeds, for no time above the threshold.
    roughness_coefficient_m3_range : tuple of 2 float, m^3
        Its range over the seeds.
    depth_gauge_4m_m : float, m
        Mean depth gauge over 4 m of that floor.
    iso8608_class : str
        Its ISO 8608 class.
    exceedance_share : float
        Median share of time above the threshold on it.
    weber_ratio_max : float or None
        Largest Weber ratio of the indirect disturbances on it.
    tilt_deg_max, direction_deviation_deg_max : float or None, deg
        Largest static tilt and direction error.
    by_exceedance : tuple of wmds.studies.ExceedanceSummary
        Exceedances 0, 10 and 50 %.
    asphalt : wmds.studies.AsphaltComparison
    scale : float
        Motion scaling factor.
    minutes : float, min
        Length of the drive.
    transient_ok : bool or None
        Transient horizontal-dynamic disturbances below the thresholds (2 m/s^2 step in 50 ms,
        and along the drive).
    transient_max_horizontal_accel_mps2 : float or None, m/s^2
        Largest such step below all transient thresholds.
    """

    roughness_coefficient_m3: float
    roughness_coefficient_m3_range: tuple[float, float]
    depth_gauge_4m_m: float
    iso8608_class: str
    exceedance_share: float
    weber_ratio_max: float | None
    tilt_deg_max: float | None
    direction_deviation_deg_max: float | None
    by_exceedance: tuple[ExceedanceSummary, ...]
    asphalt: AsphaltComparison
    scale: float
    minutes: float
    transient_ok: bool | None
    transient_max_horizontal_accel_mps2: float | None


@dataclass(frozen=True)
class MainJobVertical(Result):
    """Vertical dynamics on the default floor and the acceptable floor.

    Attributes
    ----------
    default_floor_roughness_coefficient_m3 : float, m^3
        The default floor.
    a_v_max_mps2 : float, m/s^2
        Largest running total vibration value at the head on it.
    share_above_threshold : float
        Share of time with a_v above the threshold.
    threshold_mps2 : float, m/s^2
        The perception threshold.
    acceptable : MainJobAcceptable
    """

    default_floor_roughness_coefficient_m3: float
    a_v_max_mps2: float
    share_above_threshold: float
    threshold_mps2: float
    acceptable: MainJobAcceptable


@dataclass(frozen=True)
class MainJobHexapod(Result):
    """Vertical-dynamics control by the hexapod (06-hexapod.md): the CLC design and OLC analysis
    of :func:`wmds.hexapod.design_control`, the robustness of :func:`wmds.hexapod.robustness`,
    the acceptable floor with control, and the legs' use against roughness
    (:func:`wmds.studies.hexapod_requirements`).

    Attributes
    ----------
    control_variant : str
        CLC variant of the design ("ideal").
    dead_time_s : float, s
        Dead time the loops were designed and analysed with.
    clc_<dof>_relative_attenuation : float
        Lambda of CLC (controlled / locked weighted r.m.s.), DoF heave, pitch, roll.
    clc_<dof>_relative_attenuation_db : float, dB
    clc_<dof>_phase_margin_deg : float, deg
    clc_<dof>_gain_margin_db : float or None, dB
        None: no phase crossover below 0 dB (infinite).
    clc_<dof>_stable : bool
    olc_<dof>_stable_without_dead_time, olc_<dof>_stable : bool
        Open-loop compensation stable without / with the dead time.
    olc_<dof>_relative_attenuation : float or None
        Lambda of OLC with the dead time (None: unstable).
    command_bandwidth_hz : float, Hz
        Pre-filtered heave command response within +-3 dB up to this frequency.
    robustness_variant : str
        Variant of the robustness maps ("robust").
    robust_<dof>_max_stable_frequency_increase : float
        Largest relative natural-frequency increase (0.3 = +30 %) the robust loop stays stable
        at (the sweep's end when it never fails).
    robust_frequency_increase_sweep_end : float
        The largest increase of the sweep.
    robust_<dof>_dead_time_break_even_s : float, s
        Largest dead time up to which the robust CLC still beats no control.
    acceptable_roughness_without_control_m3, acceptable_roughness_with_control_m3 : float, m^3
        Acceptable roughness (exceedance 0, median over seeds) with the hexapod locked and with
        CLC (``control``).
    acceptable_roughness_with_control_m3_range : tuple of 2 float, m^3
    acceptable_depth_gauge_4m_with_control_m : float, m
    acceptable_iso8608_class_with_control : str
    acceptable_control : str
        The control of the acceptable floor ("clc-ideal").
    asphalt_acceptable_with_control : bool
    acceptable_by_exceedance_with_control : tuple of wmds.studies.ExceedanceSummary
    hexapod_stroke_used_m, hexapod_velocity_used_mps, hexapod_acceleration_used_mps2 : float
        Largest leg use over the seeds on the acceptable floors with control (exceedance 0).
    hexapod_stroke_limit_m, hexapod_velocity_limit_mps, hexapod_acceleration_limit_mps2 : float
    hexapod_within_limits : bool
    requirements_minutes : float, min
        Length of the drive of the requirements sweep.
    requirements_control : str
    requirements_rows : tuple of wmds.studies.RequirementRow
    requirements_roughest_within_limits_m3 : float or None, m^3
        Roughest floor of the sweep with every leg within its limits (None: none).
    requirements_roughest_within_limits_class : str or None
        Its ISO 8608 class.
    """

    control_variant: str
    dead_time_s: float
    clc_heave_relative_attenuation: float
    clc_heave_relative_attenuation_db: float
    clc_heave_phase_margin_deg: float
    clc_heave_gain_margin_db: float | None
    clc_heave_stable: bool
    clc_pitch_relative_attenuation: float
    clc_pitch_relative_attenuation_db: float
    clc_pitch_phase_margin_deg: float
    clc_pitch_gain_margin_db: float | None
    clc_pitch_stable: bool
    clc_roll_relative_attenuation: float
    clc_roll_relative_attenuation_db: float
    clc_roll_phase_margin_deg: float
    clc_roll_gain_margin_db: float | None
    clc_roll_stable: bool
    olc_heave_stable_without_dead_time: bool
    olc_heave_stable: bool
    olc_heave_relative_attenuation: float | None
    olc_pitch_stable_without_dead_time: bool
    olc_pitch_stable: bool
    olc_pitch_relative_attenuation: float | None
    olc_roll_stable_without_dead_time: bool
    olc_roll_stable: bool
    olc_roll_relative_attenuation: float | None
    command_bandwidth_hz: float
    robustness_variant: str
    robust_heave_max_stable_frequency_increase: float
    robust_pitch_max_stable_frequency_increase: float
    robust_roll_max_stable_frequency_increase: float
    robust_frequency_increase_sweep_end: float
    robust_heave_dead_time_break_even_s: float
    robust_pitch_dead_time_break_even_s: float
    robust_roll_dead_time_break_even_s: float
    acceptable_control: str
    acceptable_roughness_without_control_m3: float
    acceptable_roughness_with_control_m3: float
    acceptable_roughness_with_control_m3_range: tuple[float, float]
    acceptable_depth_gauge_4m_with_control_m: float
    acceptable_iso8608_class_with_control: str
    asphalt_acceptable_with_control: bool
    acceptable_by_exceedance_with_control: tuple[ExceedanceSummary, ...]
    hexapod_stroke_used_m: float | None
    hexapod_velocity_used_mps: float | None
    hexapod_acceleration_used_mps2: float | None
    hexapod_stroke_limit_m: float
    hexapod_velocity_limit_mps: float
    hexapod_acceleration_limit_mps2: float
    hexapod_within_limits: bool | None
    requirements_minutes: float
    requirements_control: str
    requirements_rows: tuple[RequirementRow, ...]
    requirements_roughest_within_limits_m3: float | None
    requirements_roughest_within_limits_class: str | None


@dataclass(frozen=True)
class MainJobEnergy(Result):
    """Energy of the urban drive (values of the powertrain's energy summary).

    Attributes
    ----------
    energy_kwh : float, kWh
        Net energy from the accumulator.
    energy_per_hour_kwh : float, kWh/h
    mean_power_w, peak_power_w : float, W
    min_soc : float
        Lowest state of charge.
    run_time_h : float or None, h
        Run time full to empty at this consumption.
    energy_by_consumer_kwh : mapping of str to float, kWh
    recuperated_kwh, losses_kwh : float, kWh
    session_h : float, h
        Session length of the energy criterion.
    scale : float
        Motion scaling factor of the drive.
    minutes : float, min
        Length of the drive.
    """

    energy_kwh: float
    energy_per_hour_kwh: float
    mean_power_w: float
    peak_power_w: float
    min_soc: float
    run_time_h: float | None
    energy_by_consumer_kwh: Mapping[str, float]
    recuperated_kwh: float
    losses_kwh: float
    session_h: float
    scale: float
    minutes: float


@dataclass(frozen=True)
class MainJobLatency(Result):
    """Headline of the quick latency campaign (fields of :class:`wmds.latency.LatencyStudy`).

    Attributes
    ----------
    worst_case : str
        Case of the worst IACL_50%.
    worst_iacl50_s, worst_iaclgain_s : float or None, s
        Worst IACL_50% and IACL_gain, simulator's part (None: not reached).
    steer_90deg_step_s : float, s
        Time-optimal 90 deg steering step.
    verdict : wmds.latency.LatencyVerdict
    """

    worst_case: str
    worst_iacl50_s: float | None
    worst_iaclgain_s: float | None
    steer_90deg_step_s: float
    verdict: LatencyVerdict


@dataclass(frozen=True)
class MainJobPerception(Result):
    """The design's perception thresholds and the weightings shown.

    Attributes
    ----------
    thresholds : wmds.design.PerceptionThresholds
        Its fields (SI units) come first in the JSON, at top level.
    weightings : tuple of str
        Names of the ISO 2631-1 weightings.
    """

    thresholds: PerceptionThresholds = json_field(flatten=True)
    weightings: tuple[str, ...]


@dataclass(frozen=True)
class MainJobTyre(Result):
    """One tyre of the report's tyre comparison.

    Attributes
    ----------
    tyre : str
    acceptable_roughness_m3 : float, m^3
        Acceptable roughness (exceedance 0, the hexapod locked).
    acceptable_roughness_with_control_m3 : float or None, m^3
        With the report's CLC (``MainJobTyres.control``).
    heave_frequency_hz : float, Hz
    weber_ratio_max : float
        Wheel-load variations on the reference floor as the Weber ratio of the drive force.
    tilt_deg_max : float, deg
        Static tilt from tyre deflection under sustained horizontal acceleration.
    weighted_rms_z_mps2 : float, m/s^2
        Wk-weighted r.m.s. of the head's vertical acceleration on the reference floor.
    clc_ideal_heave_attenuation_db, clc_robust_heave_attenuation_db : float, dB
        20 log10 Lambda of the heave CLC, ideal and robust design.
    """

    tyre: str
    acceptable_roughness_m3: float
    acceptable_roughness_with_control_m3: float | None
    heave_frequency_hz: float
    weber_ratio_max: float
    tilt_deg_max: float
    weighted_rms_z_mps2: float
    clc_ideal_heave_attenuation_db: float
    clc_robust_heave_attenuation_db: float


@dataclass(frozen=True)
class MainJobTyres(Result):
    """Solid against pneumatic tyres (:func:`wmds.studies.tyre_comparison`, one floor seed, the
    report's drive and scale).

    Attributes
    ----------
    scale : float
    control : str
        Controller of the floors with control.
    reference_roughness_coefficient_m3 : float, m^3
        The reference floor: the first tyre's acceptable floor (exceedance 0).
    roughness_ratio : float
        The second tyre's acceptable roughness over the first's (exceedance 0, no control).
    tyres : tuple of MainJobTyre
    """

    scale: float
    control: str
    reference_roughness_coefficient_m3: float
    roughness_ratio: float
    tyres: tuple[MainJobTyre, ...]


@dataclass(frozen=True)
class MainJobVerdict(Result):
    """One criterion of the main job.

    Attributes
    ----------
    criterion : str
        Its key in :class:`MainJobVerdicts`.
    passed : bool
    value, limit : str
        What was found and what it was held against, in words with units.
    """

    criterion: str
    passed: bool
    value: str
    limit: str


@dataclass(frozen=True)
class MainJobVerdicts(Result):
    """Every verdict of the main job, one boolean per criterion (``summary.json``'s ``verdicts``).

    Attributes
    ----------
    floor : bool
        The default floor's vibration at the driver's head stays below the threshold all the time.
    tracking : bool
        The motion cueing keeps tilt rate, tilt acceleration and washout below their thresholds,
        and the platform stays inside its driving area.
    friction : bool
        No wheel needs more than its friction or lifts off.
    vertical : bool
        Asphalt (2 mm depth gauge over 4 m) is an acceptable floor, the hexapod locked.
    vertical_with_control : bool
        The same with the report's hexapod control, the hexapod within its limits.
    transient : bool
        Transient horizontal-dynamic disturbances below their thresholds.
    steering : bool
        The 90 deg steering step within its required time.
    energy : bool
        The accumulator lasts the session length.
    latency_upper : bool
        IACL_50% and IACL_gain within their limits in every case.
    latency_lower : bool
        No cue leads the visual latency.
    all_passed : bool
    details : tuple of MainJobVerdict
        The same with values and limits, in report order.
    """

    floor: bool
    tracking: bool
    friction: bool
    vertical: bool
    vertical_with_control: bool
    transient: bool
    steering: bool
    energy: bool
    latency_upper: bool
    latency_lower: bool
    all_passed: bool
    details: tuple[MainJobVerdict, ...]


@dataclass(frozen=True)
class MainJobSummary(Result):
    """Result of :func:`wmds.report.run_main_job`; ``to_dict()`` is ``summary.json``.

    Attributes
    ----------
    wmds_version : str
    design : str
        Design name.
    floor : MainJobFloor
    depth_gauge_relation : MainJobDepthGauge
    horizontal : MainJobHorizontal
    vertical : MainJobVertical
    hexapod : MainJobHexapod
    tyres : MainJobTyres
    energy : MainJobEnergy
    latency : MainJobLatency
    perception : MainJobPerception
    verdicts : MainJobVerdicts
        Every verdict, one boolean per criterion.
    elapsed_s : float, s
        Wall time of the job.
    """

    wmds_version: str
    design: str
    floor: MainJobFloor
    depth_gauge_relation: MainJobDepthGauge
    horizontal: MainJobHorizontal
    vertical: MainJobVertical
    hexapod: MainJobHexapod
    tyres: MainJobTyres
    energy: MainJobEnergy
    latency: MainJobLatency
    perception: MainJobPerception
    verdicts: MainJobVerdicts
    elapsed_s: float
