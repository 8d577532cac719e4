"""Acceleration-cue latency campaigns on the virtual prototype (07-power-latency.md).

Each condition is one closed-loop platform simulation (``wmds.platform.simulate_platform``) of
a constructed reference: an acceleration step (lateral or longitudinal, in the platform frame)
or the virtual car's response to a 90 deg steering-wheel step, from a constructed state (speed,
direction of travel, wheel angles). The platform is deterministic; the "repetitions" add
independent measurement noise to the same response, then filter and read the indicators.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, fields

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError
from wmds._results import Result, json_field
from wmds.design import Design
from wmds.latency._cases import CASES, classify_case, wrap_angle
from wmds.latency._indicators import (
    filter_group_delay_s,
    indicator_times,
    measurement_filter,
    measurement_noise,
)
from wmds.latency._vehicle import CAR_RELAXATION_LENGTH_M, relaxed_steering_step

_DEG = math.pi / 180.0

#: Passenger-car IACL_50% when accelerating (07-power-latency.md, from the theses' sources):
#: (condition, electric vehicle, its IACL_50% s, combustion vehicle, its IACL_50% s).
PASSENGER_CARS: tuple[tuple[str, str, float, str, float], ...] = (
    ("standstill", "Nissan LEAF", 0.100, "gasoline equivalent", 0.400),
    ("low speed", "Nissan LEAF", 0.145, "gasoline equivalent", 0.590),
    ("constant speed", "Tesla Model S", 0.250, "BMW E92", 0.500),
    ("constant speed", "BMW ActiveE", 0.280, "BMW E82", 0.360),
    ("coasting at 20 km/h", "Nissan LEAF", 0.135, "gasoline equivalent", 0.525),
)
#: Lateral response of regular passenger cars (yaw rate to steering), s.
CAR_LATERAL_RESPONSE_S = 0.190
#: A 90 deg steering step within this time, s: the MORPHEUS table of the feasibility thesis, for
#: the prototype and the full-scale concept (checked by ``wmds design check`` and ``wmds latency``).
STEER_90DEG_REQUIREMENT_S = 0.100


@dataclass(frozen=True)
class LatencyParams:
    """Limits, measurement model and campaigns of the latency study.

    Attributes
    ----------
    iacl50_limit_s : float, s
        Upper limit of IACL_50% (0.135, "about 135 ms" in the sources; the Nissan LEAF's
        IACL_50% coasting at 20 km/h in the car table).
    iaclgain_limit_s : float, s
        Upper limit of IACL_gain [chosen 0.058]. The source's value has an illegible middle
        digit and a legible last digit 8 (0.?8 s). Read against the spec's other numbers
        (docs/latency.md, "Limits of the verdict"): 8-38 ms lie at or below the visual
        latency of tens of ms that the motion cue must not lead (``visual_latency_s``);
        108-128 ms (1?8 ms) would hardly ever bind before the 135 ms IACL_50% limit
        (0.2 m/s^2 comes before 50 % of any step above 0.4 m/s^2); a car-like response (dead
        time 25-55 ms, then a ramp or first-order rise) that reaches 50 % of a 2 m/s^2 step in
        135 ms crosses 0.2 m/s^2 after about 42-71 ms, so 78-98 ms would be weaker than the
        135 ms criterion. Of 48, 58 and 68 ms the middle one is taken; the verdict at the
        other two is in docs/latency.md. (Before: 0.100, a reading that ignored the 8.)
    gain_threshold_mps2 : float, m/s^2
        IACL_gain threshold (0.2, from the sources).
    visual_latency_s : float, s
        Latency of the visual system for the lower limit (the motion cue must not lead the
        visual one) [chosen 0.040: projection and head-mounted systems are "tens of ms"].
    filter_cutoff_hz, filter_order : float (Hz), int
        Causal Butterworth low-pass applied to every acceleration before the indicators, as to
        a measured one [chosen 30 Hz, order 2: typical of vehicle-acceleration measurements,
        above the platform's cue bandwidth; its low-frequency delay is sqrt(2)/omega_c =
        7.5 ms, and it delays an ideal step's 50 % crossing by about 7 ms].
    noise_rms_mps2 : float, m/s^2
        White sensor noise at the sample rate before filtering [chosen 0.05: a MEMS
        accelerometer of about 200 ug/sqrt(Hz) over 500 Hz; about 0.013 m/s^2 after the filter,
        far below the 0.2 m/s^2 threshold].
    repetitions : int
        Noise realisations per condition (6, as in the sources' campaigns).
    seed : int
        Seed of the noise; realisation r uses the same numbers in every condition (common
        random numbers, so conditions compare without noise differences).
    sample_rate_hz : float, Hz
        Simulation and measurement rate (1000, the toolkit's default).
    lead_s, window_s : float, s
        Time simulated before and after the step [chosen 0.3, 1.5: the pre-step state settles
        and every response peaks within the window].
    baseline_s : float, s
        Pre-step window whose mean is subtracted before the indicators [chosen 0.1].
    standstill_speed_mps, heading_tolerance_rad : float
        Case classifier limits (see :func:`classify_case`) [chosen 0.1 m/s, 0.1 rad].
    amplitudes_mps2 : tuple of float, m/s^2
        Campaign 1: lateral step amplitudes (1 ... 8 in 1 m/s^2 steps, from the sources).
    low_speed_mps : float, m/s
        Campaign 1: the "low initial speed" [chosen 0.5].
    step_amplitude_mps2 : float, m/s^2
        Campaigns 2a and case 2: the fixed step amplitude [chosen 2.0, a brisk urban value].
    speeds_mps : tuple of float, m/s
        Campaigns 2a, 2b: initial speeds "0 ... several m/s" [chosen 0, 0.5, 1, 2, 4, 6, 8].
    steering_wheel_angle_rad : float, rad
        Campaign 2b: the steering-wheel step (pi/2, from the sources), through the linear
        single-track car (``wmds.scenario.SingleTrackParams``) with relaxed tyre forces.
    car_relaxation_length_m : float, m
        Relaxation length of the virtual car's tyres [chosen 0.5, see ``_vehicle``].
    misalignments_rad : tuple of float, rad
        Case 2 at standstill: wheel angles off the demanded direction [chosen 0, 30, 60, 90 deg].
    heading_offsets_rad : tuple of float, rad
        Case 2 at speed: platform heading minus the virtual car's [chosen 30, 60 deg].
    heading_offset_speed_mps : float, m/s
        Case 2 at speed: the speed [chosen 2.0].
    comparison_speeds_mps : tuple of 4 float, m/s
        Longitudinal steps for the car table: standstill, low speed, constant speed, coasting
        at 20 km/h [chosen 0, 2, 8, 20/3.6].
    """

    iacl50_limit_s: float = 0.135
    iaclgain_limit_s: float = 0.058
    gain_threshold_mps2: float = 0.2
    visual_latency_s: float = 0.040
    filter_cutoff_hz: float = 30.0
    filter_order: int = 2
    noise_rms_mps2: float = 0.05
    repetitions: int = 6
    seed: int = 0
    sample_rate_hz: float = 1000.0
    lead_s: float = 0.3
    window_s: float = 1.5
    baseline_s: float = 0.1
    standstill_speed_mps: float = 0.1
    heading_tolerance_rad: float = 0.1
    amplitudes_mps2: tuple[float, ...] = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)
    low_speed_mps: float = 0.5
    step_amplitude_mps2: float = 2.0
    speeds_mps: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0, 4.0, 6.0, 8.0)
    steering_wheel_angle_rad: float = math.pi / 2
    car_relaxation_length_m: float = CAR_RELAXATION_LENGTH_M
    misalignments_rad: tuple[float, ...] = (0.0, 30 * _DEG, 60 * _DEG, 90 * _DEG)
    heading_offsets_rad: tuple[float, ...] = (30 * _DEG, 60 * _DEG)
    heading_offset_speed_mps: float = 2.0
    comparison_speeds_mps: tuple[float, float, float, float] = (0.0, 2.0, 8.0, 20.0 / 3.6)

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            vals = value if isinstance(value, tuple) else (value,)
            if not all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in vals):
                raise ParameterError(f"LatencyParams.{name} must be finite and >= 0, got {value!r}")
        for name in ("iacl50_limit_s", "iaclgain_limit_s", "gain_threshold_mps2", "filter_cutoff_hz",
                     "sample_rate_hz", "window_s", "lead_s", "standstill_speed_mps", "step_amplitude_mps2"):
            if getattr(self, name) <= 0:
                raise ParameterError(f"LatencyParams.{name} must be positive")
        if self.baseline_s > self.lead_s:
            raise ParameterError("LatencyParams.baseline_s must not exceed lead_s")
        if self.filter_cutoff_hz >= 0.5 * self.sample_rate_hz:
            raise ParameterError("LatencyParams.filter_cutoff_hz must lie below the Nyquist frequency")
        if int(self.filter_order) != self.filter_order or self.filter_order < 1:
            raise ParameterError("LatencyParams.filter_order must be a positive integer")
        if int(self.repetitions) != self.repetitions or self.repetitions < 1:
            raise ParameterError("LatencyParams.repetitions must be a positive integer")
        if any(m > math.pi / 2 + 1e-12 for m in self.misalignments_rad):
            raise ParameterError("LatencyParams.misalignments_rad: at most pi/2 (the controller never turns more)")
        if len(self.comparison_speeds_mps) != 4:
            raise ParameterError("LatencyParams.comparison_speeds_mps needs 4 speeds (standstill, low, "
                                 "constant, coasting)")

    @classmethod
    def quick(cls, **overrides) -> LatencyParams:
        """The reduced campaign of ``wmds latency --quick`` (every case, fewer conditions)."""
        base = dict(amplitudes_mps2=(2.0, 8.0), speeds_mps=(0.0, 2.0, 6.0),
                    misalignments_rad=(0.0, 90 * _DEG), heading_offsets_rad=(45 * _DEG,), repetitions=3)
        return cls(**{**base, **overrides})


@dataclass(frozen=True)
class LatencyCondition:
    """One simulated condition.

    Attributes
    ----------
    campaign : str
        ``"1"`` (amplitude), ``"2a"`` (speed), ``"2b"`` (steering step), ``"2"`` (different
        heading / misaligned wheels), ``"cars"`` (comparison with passenger cars).
    kind : str
        ``"step"`` (acceleration step of ``amplitude_mps2``) or ``"steering"`` (the virtual car's
        response to the steering-wheel step).
    direction : str
        ``"lateral"`` (y of the platform/driver) or ``"longitudinal"`` (x).
    amplitude_mps2 : float, m/s^2
        Signed step target (steps); ignored for steering steps (give 0).
    speed_mps : float, m/s
        Initial platform speed.
    course_rad : float, rad
        Direction of the initial velocity in the platform frame (0: forwards). With the
        reference's heading fixed, it is the virtual car's heading minus the platform's.
    wheel_angle_rad : float or None, rad
        Initial steering angle of all wheels; None: along the contact-point velocity (moving)
        or along x (standstill, as left by driving forwards).
    heading_offset_rad : float or None, rad
        Platform heading minus the virtual car's for the classifier; None: ``-course_rad``.
    """

    campaign: str
    kind: str
    direction: str
    amplitude_mps2: float
    speed_mps: float
    course_rad: float = 0.0
    wheel_angle_rad: float | None = None
    heading_offset_rad: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("step", "steering"):
            raise ParameterError(f"LatencyCondition.kind = {self.kind!r}; use 'step' or 'steering'")
        if self.direction not in ("lateral", "longitudinal"):
            raise ParameterError(f"LatencyCondition.direction = {self.direction!r}; use 'lateral' or 'longitudinal'")
        if self.kind == "step" and not (math.isfinite(self.amplitude_mps2) and self.amplitude_mps2 != 0):
            raise ParameterError("LatencyCondition.amplitude_mps2 must be finite and non-zero for a step")
        if not (math.isfinite(self.speed_mps) and self.speed_mps >= 0):
            raise ParameterError("LatencyCondition.speed_mps must be finite and >= 0")
        if self.kind == "steering" and (self.speed_mps <= 0 or self.direction != "lateral"):
            raise ParameterError("a steering step needs a positive speed and is read laterally")


@dataclass(frozen=True, eq=False)
class ConditionRun:
    """Result of :func:`run_condition`.

    Attributes
    ----------
    condition : LatencyCondition
    entry : dict
        JSON-ready indicators of the condition (see :func:`latency_study`).
    t_s : ndarray, s
        Time relative to the step.
    demand_mps2 : ndarray, m/s^2
        The demanded acceleration along the demand direction (unfiltered).
    clean_mps2 : ndarray, m/s^2
        The simulated acceleration at the driver along the demand, filtered, without noise.
    measured_mps2 : ndarray, m/s^2
        The first noisy, filtered realisation (what a measurement would show).
    wheel_angle_rad : ndarray, rad
        Steering angle of wheel 1.
    """

    condition: LatencyCondition
    entry: dict
    t_s: NDArray[np.float64]
    demand_mps2: NDArray[np.float64]
    clean_mps2: NDArray[np.float64]
    measured_mps2: NDArray[np.float64]
    wheel_angle_rad: NDArray[np.float64] = field(repr=False)


def _nan_to_none(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


def run_condition(design: Design, cond: LatencyCondition, params: LatencyParams | None = None) -> ConditionRun:
    """Simulate one condition and read its indicators over the noise repetitions.

    The acceleration at the driver is the platform's specific force at the head
    (``f_head_x/y_mps2``, platform frame; the hexapod is ideal in the horizontal chain) read
    along the demand. Indicators: on the noisy, filtered signal, per repetition; the demand's own
    indicators (unfiltered: the virtual car's response, zero for a step; filtered: an ideal
    platform's) come along so the filter's and the car's parts can be told apart.
    """
    from wmds.platform import simulate_platform

    p = params or LatencyParams()
    fs = p.sample_rate_hz
    dt = 1.0 / fs
    n_lead = int(round(p.lead_s * fs))
    n = n_lead + int(round(p.window_s * fs)) + 1
    t = np.arange(n) * dt
    t_step = float(t[n_lead])
    axis = 0 if cond.direction == "longitudinal" else 1
    v = cond.speed_mps
    initial = {"v_x_mps": v * math.cos(cond.course_rad), "v_y_mps": v * math.sin(cond.course_rad)}
    if cond.kind == "step":
        demand = np.where(np.arange(n) >= n_lead, cond.amplitude_mps2, 0.0)
        ref = {"a_cmd_x_mps2": demand if axis == 0 else np.zeros(n),
               "a_cmd_y_mps2": demand if axis == 1 else np.zeros(n)}
        target: float | None = cond.amplitude_mps2
    else:
        car = relaxed_steering_step(v, p.steering_wheel_angle_rad, t, t_step,
                                    relaxation_length_m=p.car_relaxation_length_m)
        ref = {"a_cmd_x_mps2": car["a_x_mps2"], "a_cmd_y_mps2": car["a_y_mps2"], "psi_rad": car["psi_rad"]}
        demand = car["a_y_mps2"]
        target = None
    if cond.wheel_angle_rad is not None:
        wheels: float | None = cond.wheel_angle_rad
    elif v == 0.0:
        wheels = 0.0
    else:
        wheels = None
    res = simulate_platform(design, t, ref, initial=initial, initial_steering_rad=wheels)
    f = np.asarray(res["f_head_x_mps2"] if axis == 0 else res["f_head_y_mps2"])
    cross = np.asarray(res["f_head_y_mps2"] if axis == 0 else res["f_head_x_mps2"])
    delta0 = np.full(3, cond.course_rad if wheels is None else wheels)
    demand_angle = 0.0 if axis == 0 else math.pi / 2
    if target is not None and target < 0:
        demand_angle += math.pi
    offset = -cond.course_rad if cond.heading_offset_rad is None else cond.heading_offset_rad
    lc = classify_case(v, demand_angle, delta0, offset, standstill_speed_mps=p.standstill_speed_mps,
                       heading_tolerance_rad=p.heading_tolerance_rad)

    def filt(x):
        return measurement_filter(x, dt, p.filter_cutoff_hz, p.filter_order)

    kw = dict(gain_threshold_mps2=p.gain_threshold_mps2, baseline_s=p.baseline_s)
    veh = indicator_times(t, demand, t_step, target_mps2=target, **kw)
    ideal = indicator_times(t, filt(demand), t_step, target_mps2=target, **kw)
    raw = indicator_times(t, f, t_step, target_mps2=target, **kw)  # unfiltered, noise-free
    clean = filt(f)
    # only the demand side can make a condition unmeasurable (a steering step whose car response
    # stays below the gain threshold); a platform that misses a level has infinite latency
    measurable = target is not None or veh.peak_mps2 >= p.gain_threshold_mps2
    i50, ig = [], []
    measured = clean
    for r in range(p.repetitions):
        rng = np.random.default_rng([p.seed, r])
        m = filt(f + measurement_noise(n, p.noise_rms_mps2, rng))
        if r == 0:
            measured = m
        ind = indicator_times(t, m, t_step, target_mps2=target, **kw)
        i50.append(ind.iacl50_s)
        ig.append(ind.iaclgain_s)
    i50a, iga = np.array(i50), np.array(ig)
    ok_reps = int(np.sum(np.isfinite(i50a) & np.isfinite(iga)))
    # a condition counts as reached only if every repetition crosses both levels (the worst
    # repetition decides, and a missed crossing is an infinite one)
    reached = bool(measurable and ok_reps == p.repetitions)
    after = slice(n_lead, n)
    sense = 1.0 if target is None or target > 0 else -1.0
    beyond = bool(np.any(res["beyond_friction"][after] > 0))
    settle = math.nan
    if lc.misalignment_rad > 0.05 and not lc.moving and not beyond:
        # wheel 1 turns to the nearer heading along the demand; settled within 2 % of the turn
        turn = float(wrap_angle(demand_angle - delta0[0]))
        if abs(turn) > math.pi / 2:
            turn -= math.copysign(math.pi, turn)
        d1 = np.asarray(res["delta1_rad"])[after]
        bad = np.flatnonzero(np.abs(d1 - delta0[0] - turn) > 0.02 * abs(turn))
        settle = (bad[-1] + 1) * dt if bad.size else 0.0

    def agg(a, fn):  # None where any repetition missed the level (or not measurable)
        return float(fn(a)) if measurable and np.all(np.isfinite(a)) else None

    onset = raw.iaclgain_s - veh.iaclgain_s if measurable else math.nan

    entry = {
        "case": lc.case,
        "campaign": cond.campaign,
        "kind": cond.kind,
        "direction": cond.direction,
        "amplitude_mps2": float(cond.amplitude_mps2) if target is not None else float(sense * veh.peak_mps2),
        "speed_mps": float(v),
        "misalignment_deg": math.degrees(lc.misalignment_rad),
        "heading_offset_deg": math.degrees(float(offset)) + 0.0,
        "measurable": bool(measurable),
        "reached": reached,
        "repetitions_reached": ok_reps if measurable else 0,
        "iacl50_s": agg(i50a, np.mean),
        "iacl50_max_s": agg(i50a, np.max),
        "iaclgain_s": agg(iga, np.mean),
        "iaclgain_min_s": agg(iga, np.min),
        "iaclgain_max_s": agg(iga, np.max),
        "vehicle_iacl50_s": _nan_to_none(veh.iacl50_s) if measurable else None,
        "vehicle_iaclgain_s": _nan_to_none(veh.iaclgain_s) if measurable else None,
        "ideal_iacl50_s": _nan_to_none(ideal.iacl50_s) if measurable else None,
        "ideal_iaclgain_s": _nan_to_none(ideal.iaclgain_s) if measurable else None,
        "raw_iacl50_s": _nan_to_none(raw.iacl50_s) if measurable else None,
        "raw_iaclgain_s": _nan_to_none(raw.iaclgain_s) if measurable else None,
        "onset_iaclgain_s": _nan_to_none(onset),
        "peak_mps2": float(sense * clean[after].max() if sense > 0 else clean[after].min()),
        "cross_axis_peak_mps2": float(np.abs(filt(cross)[after]).max()),
        "beyond_friction": beyond,
        "steer_settle_s": _nan_to_none(settle),
        "condition": asdict(cond),
    }
    return ConditionRun(cond, entry, t[after] - t_step, demand[after], clean[after], measured[after],
                        np.asarray(res["delta1_rad"])[after])


def campaign_conditions(params: LatencyParams | None = None) -> list[LatencyCondition]:
    """The conditions of the study (campaigns 1, 2a, 2b and the different-heading case 2)."""
    p = params or LatencyParams()
    a = p.step_amplitude_mps2
    c: list[LatencyCondition] = []
    c += [LatencyCondition("1", "step", "lateral", amp, p.low_speed_mps) for amp in p.amplitudes_mps2]
    c += [LatencyCondition("2a", "step", "lateral", a, v) for v in p.speeds_mps]
    c += [LatencyCondition("2a", "step", "longitudinal", a, v) for v in p.speeds_mps]
    c += [LatencyCondition("2b", "steering", "lateral", 0.0, v) for v in p.speeds_mps if v > 0]
    # case 2 near standstill: the washout has turned the platform (offset 90 deg); the wheels
    # stand off the demand (y) by m (wheel angle pi/2 - m); m = 90 deg: wheels along x
    for m in p.misalignments_rad:
        c.append(LatencyCondition("2", "step", "lateral", a, 0.0, wheel_angle_rad=math.pi / 2 - m,
                                  heading_offset_rad=math.pi / 2))
    if p.misalignments_rad:
        worst = math.pi / 2 - max(p.misalignments_rad)
        if p.amplitudes_mps2 and max(p.amplitudes_mps2) != a:  # the bound at the largest amplitude
            c.append(LatencyCondition("2", "step", "lateral", max(p.amplitudes_mps2), 0.0, wheel_angle_rad=worst,
                                      heading_offset_rad=math.pi / 2))
        # longitudinal demand (x) with the wheels off it by the largest misalignment
        c.append(LatencyCondition("2", "step", "longitudinal", a, 0.0, wheel_angle_rad=math.pi / 2 - worst,
                                  heading_offset_rad=math.pi / 2))
    # case 2 at speed: the platform travels at an angle to its heading (wheels along the velocity)
    for off in p.heading_offsets_rad:
        for direction in ("lateral", "longitudinal"):
            c.append(LatencyCondition("2", "step", direction, a, p.heading_offset_speed_mps, course_rad=off))
    return c


@dataclass(frozen=True)
class LatencyCaseResult(Result):
    """The indicators of one condition of the study (from :attr:`ConditionRun.entry`).

    Attributes
    ----------
    case : str
        Case of the classifier (one of the seven ``CASES``, ``1.2`` ... ``2.1.2``).
    campaign, kind, direction : str
        As in :class:`LatencyCondition`.
    amplitude_mps2 : float, m/s^2
        Signed step target (steering steps: the demand's signed peak).
    speed_mps : float, m/s
        Initial speed.
    misalignment_deg, heading_offset_deg : float, deg
        Wheel misalignment against the demand, platform heading minus the virtual car's.
    measurable : bool
        False only where the car's own response stays below the gain threshold.
    reached : bool
        Every repetition crossed both levels.
    repetitions_reached : int
        Repetitions that crossed both levels.
    iacl50_s, iacl50_max_s : float or None, s
        IACL_50% mean and worst over the repetitions (raw, as measured; None: a repetition
        never reached the level).
    iaclgain_s, iaclgain_min_s, iaclgain_max_s : float or None, s
        IACL_gain mean, fastest and worst.
    vehicle_iacl50_s, vehicle_iaclgain_s : float or None, s
        The demand's own indicators (unfiltered: the virtual car's response).
    ideal_iacl50_s, ideal_iaclgain_s : float or None, s
        The demand's indicators through the measurement filter (an ideal platform's).
    raw_iacl50_s, raw_iaclgain_s : float or None, s
        The platform's indicators, unfiltered and noise-free.
    onset_iaclgain_s : float or None, s
        ``raw_iaclgain_s`` minus the car's own (the lower-limit measure).
    peak_mps2, cross_axis_peak_mps2 : float, m/s^2
        Peak along the demand (signed) and across it (filtered, noise-free).
    beyond_friction : bool
        The demand exceeded the friction after the step.
    steer_settle_s : float or None, s
        Settling of wheel 1 within 2 % of its turn (standstill re-orientations only).
    condition : LatencyCondition
        The simulated condition.
    """

    case: str
    campaign: str
    kind: str
    direction: str
    amplitude_mps2: float
    speed_mps: float
    misalignment_deg: float
    heading_offset_deg: float
    measurable: bool
    reached: bool
    repetitions_reached: int
    iacl50_s: float | None
    iacl50_max_s: float | None
    iaclgain_s: float | None
    iaclgain_min_s: float | None
    iaclgain_max_s: float | None
    vehicle_iacl50_s: float | None
    vehicle_iaclgain_s: float | None
    ideal_iacl50_s: float | None
    ideal_iaclgain_s: float | None
    raw_iacl50_s: float | None
    raw_iaclgain_s: float | None
    onset_iaclgain_s: float | None
    peak_mps2: float
    cross_axis_peak_mps2: float
    beyond_friction: bool
    steer_settle_s: float | None
    condition: LatencyCondition

    @classmethod
    def from_run(cls, run: ConditionRun) -> LatencyCaseResult:
        """The typed entry of a :func:`run_condition` result."""
        return cls(**{**run.entry, "condition": run.condition})


@dataclass(frozen=True)
class CaseSummary(Result):
    """Worst latency of the measurable conditions of one case.

    Attributes
    ----------
    wmds_iacl50_max_s, wmds_iaclgain_max_s : float or None, s
        Worst IACL_50% and IACL_gain, the simulator's part (the virtual car's own response time
        subtracted; None if a condition was not reached).
    conditions : int
        Measurable conditions of the case.
    not_reached : int
        Of them, not reached.
    """

    wmds_iacl50_max_s: float | None
    wmds_iaclgain_max_s: float | None
    conditions: int
    not_reached: int


@dataclass(frozen=True)
class NotReached(Result):
    """A measurable condition whose levels were missed in some repetition.

    Attributes
    ----------
    case, campaign, kind, direction : str
    amplitude_mps2 : float, m/s^2
    speed_mps : float, m/s
    misalignment_deg : float, deg
    peak_mps2 : float, m/s^2
        Peak reached along the demand.
    repetitions_reached : int
    """

    case: str
    campaign: str
    kind: str
    direction: str
    amplitude_mps2: float
    speed_mps: float
    misalignment_deg: float
    peak_mps2: float
    repetitions_reached: int


@dataclass(frozen=True)
class LowerLimit(Result):
    """The lower limit: the motion cue must not lead the visual one.

    Attributes
    ----------
    visual_latency_s : float, s
        Latency of the visual system.
    fastest_iaclgain_s : float or None, s
        Earliest gain crossing (unfiltered, noise-free, the car's own time subtracted).
    fastest_case : str or None
        Its case.
    margin_s : float or None, s
        ``fastest_iaclgain_s - visual_latency_s``.
    passed : bool
        Margin >= 0 (JSON key ``pass``).
    """

    visual_latency_s: float
    fastest_iaclgain_s: float | None
    fastest_case: str | None
    margin_s: float | None
    passed: bool = json_field(key="pass")


@dataclass(frozen=True)
class LatencyVerdict(Result):
    """The verdict against the limits.

    Attributes
    ----------
    passed : bool
        Both worst latencies reached and within their limits (JSON key ``pass``).
    iacl50_limit_s, iacl50_worst_s, iacl50_margin_s : float (or None), s
        Limit, worst value (simulator's part) and limit minus worst of IACL_50%.
    iaclgain_limit_s, iaclgain_worst_s, iaclgain_margin_s : float (or None), s
        The same for IACL_gain.
    not_reached : tuple of NotReached
    not_measurable : int
        Conditions left out (the demand stays below the gain threshold).
    lower_limit : LowerLimit
    basis : str
        How the verdict is formed.
    """

    passed: bool = json_field(key="pass")
    iacl50_limit_s: float
    iacl50_worst_s: float | None
    iacl50_margin_s: float | None
    iaclgain_limit_s: float
    iaclgain_worst_s: float | None
    iaclgain_margin_s: float | None
    not_reached: tuple[NotReached, ...]
    not_measurable: int
    lower_limit: LowerLimit
    basis: str


@dataclass(frozen=True)
class CarComparisonRow(Result):
    """One row of the comparison with passenger cars (IACL_50% when accelerating).

    Attributes
    ----------
    condition : str
        Initial condition ("standstill", "low speed", ...).
    electric_vehicle, combustion_vehicle : str
        The cars of the source.
    electric_iacl50_s, combustion_iacl50_s : float, s
        Their IACL_50%.
    wmds_iacl50_s : float or None, s
        The WMDS's (longitudinal step; raw, mean over repetitions).
    wmds_speed_mps : float, m/s
        Initial speed of the WMDS condition.
    wmds_case : str
        Its case.
    """

    condition: str
    electric_vehicle: str
    electric_iacl50_s: float
    combustion_vehicle: str
    combustion_iacl50_s: float
    wmds_iacl50_s: float | None
    wmds_speed_mps: float
    wmds_case: str


@dataclass(frozen=True)
class CarComparison(Result):
    """The WMDS against passenger cars.

    Attributes
    ----------
    rows : tuple of CarComparisonRow
    car_lateral_response_s : float, s
        Lateral response of regular cars (yaw rate to steering).
    wmds_worst_lateral_iacl50_s : float or None, s
        Worst lateral IACL_50% of the WMDS (simulator's part).
    """

    rows: tuple[CarComparisonRow, ...]
    car_lateral_response_s: float
    wmds_worst_lateral_iacl50_s: float | None


@dataclass(frozen=True)
class MeasurementFilterInfo(Result):
    """The measurement filter applied before the indicators.

    Attributes
    ----------
    kind : str
    order : int
    cutoff_hz : float, Hz
    group_delay_s : float, s
        Its low-frequency group delay.
    compensated : bool
        Whether the indicators are corrected for it (False).
    """

    kind: str
    order: int
    cutoff_hz: float
    group_delay_s: float
    compensated: bool


@dataclass(frozen=True)
class LatencyStudy(Result):
    """Result of :func:`latency_study`; ``to_dict()`` is the ``wmds latency --json`` output.

    Attributes
    ----------
    design : str
    quick : bool
        The reduced campaign.
    params : LatencyParams
        The parameters (JSON: ``dataclasses.asdict``).
    signal : str
        What was measured.
    cases : tuple of LatencyCaseResult
        One per condition of the campaigns.
    per_case : dict of str to CaseSummary
        Per case met by a measurable condition.
    worst_case : str
        Case of the worst IACL_50% (simulator's part).
    worst_iacl50_s : float or None, s
        That worst value (None: not reached).
    worst_condition : LatencyCondition
        Its condition (to redraw it).
    worst_gain_case : str
        Case of the worst IACL_gain.
    worst_iaclgain_s : float or None, s
    steer_90deg_step_s : float, s
        Time-optimal 90 deg steering step with the model's limits.
    steer_90deg_measured_s : float or None, s
        Settling of the simulated 90 deg re-orientations (worst).
    steer_90deg_requirement_s : float, s
        The requirement (:data:`STEER_90DEG_REQUIREMENT_S`, prototype and full-scale).
    verdict : LatencyVerdict
    comparison : CarComparison
    filter : MeasurementFilterInfo
    noise_rms_mps2 : float, m/s^2
        Sensor noise before the filter.
    repetitions : int
        Noise realisations per condition.
    gain_threshold_mps2 : float, m/s^2
        IACL_gain threshold.
    hexapod_dead_time_s : float, s
        The design's hexapod dead time (not included).
    hexapod_dead_time_included : bool
    elapsed_s : float, s
        Wall time.
    """

    design: str
    quick: bool
    params: LatencyParams
    signal: str
    cases: tuple[LatencyCaseResult, ...]
    per_case: dict[str, CaseSummary]
    worst_case: str
    worst_iacl50_s: float | None
    worst_condition: LatencyCondition
    worst_gain_case: str
    worst_iaclgain_s: float | None
    steer_90deg_step_s: float
    steer_90deg_measured_s: float | None
    steer_90deg_requirement_s: float
    verdict: LatencyVerdict
    comparison: CarComparison
    filter: MeasurementFilterInfo
    noise_rms_mps2: float
    repetitions: int
    gain_threshold_mps2: float
    hexapod_dead_time_s: float
    hexapod_dead_time_included: bool
    elapsed_s: float


@dataclass(frozen=True)
class LatencySummary(Result):
    """Result of :func:`latency_summary_for_report`: headline fields of the quick campaign's
    :class:`LatencyStudy` (same names, units and meaning).

    Attributes
    ----------
    design : str
    quick : bool
    worst_case, worst_gain_case : str
        Cases of the worst IACL_50% and IACL_gain.
    worst_iacl50_s, worst_iaclgain_s : float or None, s
        Those worst values, simulator's part (None: not reached).
    steer_90deg_step_s, steer_90deg_requirement_s : float, s
        Time-optimal 90 deg steering step and the requirement (prototype and full-scale).
    steer_90deg_measured_s : float or None, s
        Settling of the simulated 90 deg re-orientations.
    verdict : LatencyVerdict
    comparison : CarComparison
    per_case : dict of str to CaseSummary
    worst_condition : LatencyCondition
    filter : MeasurementFilterInfo
    gain_threshold_mps2 : float, m/s^2
    params : LatencyParams
    elapsed_s : float, s
        Wall time of the study.
    """

    design: str
    quick: bool
    worst_case: str
    worst_iacl50_s: float | None
    worst_gain_case: str
    worst_iaclgain_s: float | None
    steer_90deg_step_s: float
    steer_90deg_measured_s: float | None
    steer_90deg_requirement_s: float
    verdict: LatencyVerdict
    comparison: CarComparison
    per_case: dict[str, CaseSummary]
    worst_condition: LatencyCondition
    filter: MeasurementFilterInfo
    gain_threshold_mps2: float
    params: LatencyParams
    elapsed_s: float


def _steer_90deg_time_s(design: Design) -> float:
    """Time-optimal rest-to-rest 90 deg steering step with the steering drive's limits."""
    from wmds.platform import SteeringDrive

    return SteeringDrive.from_design(design).step_time_s(math.pi / 2)


def _minus(a: float | None, b: float | None) -> float:
    """a - b, or +inf where the platform's indicator a was not reached."""
    return math.inf if a is None else a - (b or 0.0)


def _wmds50(e: LatencyCaseResult) -> float:
    """Simulator's part of the worst IACL_50% (the car's own time subtracted); inf: not reached."""
    return _minus(e.iacl50_max_s, e.vehicle_iacl50_s)


def _wmdsg(e: LatencyCaseResult) -> float:
    """Simulator's part of the worst IACL_gain; inf: not reached."""
    return _minus(e.iaclgain_max_s, e.vehicle_iaclgain_s)


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def latency_study(
    design: Design,
    *,
    params: LatencyParams | None = None,
    quick: bool = False,
    progress: Callable[[int, int, str], None] | None = None,
) -> LatencyStudy:
    """Run the latency campaigns on the virtual prototype and judge them against the limits.

    Parameters
    ----------
    design : Design
    params : LatencyParams, optional
        Default ``LatencyParams()`` (``LatencyParams.quick()`` with ``quick=True``).
    quick : bool
        Reduced campaign (every case, fewer amplitudes, speeds and misalignments).
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each condition.

    Returns
    -------
    LatencyStudy
        ``to_dict()`` is the ``--json`` output: ``cases`` (one entry per condition: ``case``, ``campaign``, ``direction``,
        ``amplitude_mps2``, ``speed_mps``, ``misalignment_deg``, ``heading_offset_deg``,
        ``iacl50_s`` (mean over repetitions), ``iacl50_max_s``, ``iaclgain_s``,
        ``iaclgain_min_s``, ``iaclgain_max_s`` (raw, as measured; null where a repetition never
        reached the level), the demand's own ``vehicle_*`` (unfiltered) and ``ideal_*``
        (filtered) indicators, the platform's unfiltered noise-free ``raw_iacl50_s``,
        ``raw_iaclgain_s`` and ``onset_iaclgain_s`` (raw minus the car's own), ``peak_mps2``,
        ``cross_axis_peak_mps2``, ``beyond_friction``, ``steer_settle_s``, ``measurable``
        (False only where the car's own response stays below the gain threshold), ``reached``
        (every repetition crossed both levels), ``repetitions_reached``, ``condition``);
        ``worst_case``, ``worst_iacl50_s``, ``worst_gain_case``, ``worst_iaclgain_s`` (simulator
        part: the virtual car's own response time subtracted, filter included; null where the
        worst condition was not reached); ``per_case`` (per case: ``wmds_iacl50_max_s``,
        ``wmds_iaclgain_max_s`` (simulator part, null if one was not reached), ``conditions``,
        ``not_reached``); ``steer_90deg_step_s`` (time-optimal with the model's limits),
        ``steer_90deg_measured_s`` (settling of the simulated 90 deg re-orientation);
        ``verdict`` (``pass``, worst values and margins, ``not_reached``, ``not_measurable``,
        ``lower_limit``); ``comparison``; ``params`` (the :class:`LatencyParams`; JSON:
        ``dataclasses.asdict``); ``filter``, ``noise_rms_mps2``, ``repetitions``, ``signal``,
        ``hexapod_dead_time_s``, ``elapsed_s``.
    """
    t0 = time.perf_counter()
    p = params or (LatencyParams.quick() if quick else LatencyParams())
    conds = campaign_conditions(p)
    labels = ("standstill", "low speed", "constant speed", "coasting at 20 km/h")
    car_conds = [LatencyCondition("cars", "step", "longitudinal", p.step_amplitude_mps2, v)
                 for v in p.comparison_speeds_mps]
    total = len(conds) + len(car_conds)
    entries: list[LatencyCaseResult] = []
    for k, cond in enumerate(conds + car_conds):
        entries.append(LatencyCaseResult.from_run(run_condition(design, cond, p)))
        if progress is not None:
            progress(k + 1, total, f"{cond.campaign} {cond.direction} {cond.speed_mps:g} m/s")
    cases, cars = entries[: len(conds)], entries[len(conds):]
    judged = [e for e in cases if e.measurable]
    if not judged:
        raise ParameterError("no condition is measurable (every demand stays below the gain threshold); "
                             "check the campaign parameters")
    worst = max(judged, key=lambda e: (_wmds50(e), CASES.index(e.case)))
    worst_g = max(judged, key=lambda e: (_wmdsg(e), CASES.index(e.case)))
    onsets = [e for e in judged if e.onset_iaclgain_s is not None]
    fastest = min(onsets, key=lambda e: e.onset_iaclgain_s) if onsets else None
    per_case = {}
    for name in CASES:
        sel = [e for e in judged if e.case == name]
        if sel:
            per_case[name] = CaseSummary(wmds_iacl50_max_s=_finite(max(_wmds50(e) for e in sel)),
                                         wmds_iaclgain_max_s=_finite(max(_wmdsg(e) for e in sel)),
                                         conditions=len(sel), not_reached=sum(not e.reached for e in sel))
    w50, wg = _finite(_wmds50(worst)), _finite(_wmdsg(worst_g))
    not_reached = tuple(NotReached(case=e.case, campaign=e.campaign, kind=e.kind, direction=e.direction,
                                   amplitude_mps2=e.amplitude_mps2, speed_mps=e.speed_mps,
                                   misalignment_deg=e.misalignment_deg, peak_mps2=e.peak_mps2,
                                   repetitions_reached=e.repetitions_reached) for e in judged if not e.reached)
    lower = fastest.onset_iaclgain_s if fastest is not None else None
    verdict = LatencyVerdict(
        passed=bool(w50 is not None and wg is not None and w50 <= p.iacl50_limit_s and wg <= p.iaclgain_limit_s),
        iacl50_limit_s=p.iacl50_limit_s, iacl50_worst_s=w50,
        iacl50_margin_s=None if w50 is None else p.iacl50_limit_s - w50,
        iaclgain_limit_s=p.iaclgain_limit_s, iaclgain_worst_s=wg,
        iaclgain_margin_s=None if wg is None else p.iaclgain_limit_s - wg,
        not_reached=not_reached,
        not_measurable=len(cases) - len(judged),
        lower_limit=LowerLimit(visual_latency_s=p.visual_latency_s, fastest_iaclgain_s=lower,
                               fastest_case=fastest.case if fastest is not None else None,
                               margin_s=None if lower is None else lower - p.visual_latency_s,
                               passed=bool(lower is not None and lower >= p.visual_latency_s)),
        basis=("upper limits: worst repetition as measured (filtered, filter delay not compensated), the "
               "virtual car's own response time subtracted; a condition whose level is missed in any "
               "repetition is not reached (infinite latency: fail, worst and margin null); lower limit: "
               "the earliest gain crossing of the unfiltered, noise-free acceleration at the driver, the "
               "virtual car's own time subtracted"),
    )
    by_label = dict(zip(labels, cars))
    rows = []
    for cond_name, ev, ev_s, ice, ice_s in PASSENGER_CARS:
        e = by_label[cond_name]
        rows.append(CarComparisonRow(condition=cond_name, electric_vehicle=ev, electric_iacl50_s=ev_s,
                                     combustion_vehicle=ice, combustion_iacl50_s=ice_s, wmds_iacl50_s=e.iacl50_s,
                                     wmds_speed_mps=e.speed_mps, wmds_case=e.case))
    lat = [e for e in judged if e.direction == "lateral"]
    comparison = CarComparison(
        rows=tuple(rows), car_lateral_response_s=CAR_LATERAL_RESPONSE_S,
        wmds_worst_lateral_iacl50_s=_finite(max(_wmds50(e) for e in lat)) if lat else None)
    steer_opt = _steer_90deg_time_s(design)
    settles = [e.steer_settle_s for e in cases if e.steer_settle_s is not None and e.misalignment_deg > 89.0]
    fc = p.filter_cutoff_hz
    return LatencyStudy(
        design=design.name,
        quick=bool(quick),
        params=p,
        signal="f_head_mps2: specific force at the driver's head, platform frame, along the demand "
               "(the hexapod ideal in the horizontal chain)",
        cases=tuple(cases),
        per_case=per_case,
        worst_case=worst.case,
        worst_iacl50_s=w50,
        worst_condition=worst.condition,
        worst_gain_case=worst_g.case,
        worst_iaclgain_s=wg,
        steer_90deg_step_s=steer_opt,
        steer_90deg_measured_s=max(settles) if settles else None,
        steer_90deg_requirement_s=STEER_90DEG_REQUIREMENT_S,
        verdict=verdict,
        comparison=comparison,
        filter=MeasurementFilterInfo(kind="butterworth (causal)", order=int(p.filter_order), cutoff_hz=fc,
                                     group_delay_s=filter_group_delay_s(fc, int(p.filter_order)), compensated=False),
        noise_rms_mps2=p.noise_rms_mps2,
        repetitions=int(p.repetitions),
        gain_threshold_mps2=p.gain_threshold_mps2,
        hexapod_dead_time_s=design.hexapod.dead_time_s,
        hexapod_dead_time_included=False,
        elapsed_s=time.perf_counter() - t0,
    )


def latency_summary_for_report(design: Design) -> LatencySummary:
    """The quick campaign's headline numbers for the main job (about a second)."""
    s = latency_study(design, quick=True)
    return LatencySummary(**{f.name: getattr(s, f.name) for f in fields(LatencySummary)})
