"""Transient horizontal-dynamic disturbances (02-perception.md, the disturbance categories).

When the platform accelerates horizontally, the tyres' horizontal forces act at the floor, below
the centre of gravity; their moment pitches and rolls the body through its elastic elements (the
tyres, or a suspension) until the new equilibrium -- the static tilt -- is reached. The driver
feels the motion on the way there. Criterion (the theses): the unfiltered translational
acceleration at the head below the translational threshold, the rotational velocity below 6 deg/s
and the rotational acceleration below 6 deg/s^2 (``design.perception``).

The body is the linearised tyre-sprung model (:func:`wmds.vertical.horizontal_state_space`; the
hexapod locked); the responses are linear in the acceleration, so one unit response per axis
gives every direction and magnitude, and the largest acceleration that stays below all three
thresholds is the reference one over the worst ratio. Evaluated

- for an acceleration **step** of given magnitude and rise time (a linear ramp), in every
  direction: the peaks at the head, their ratios to the thresholds, the verdict, the largest
  horizontal acceleration (all directions) below the thresholds;
- along a **drive**: the platform's own horizontal acceleration (the horizontal chain), the peaks,
  the share of time below all thresholds.

The translational acceleration at the head is the body's kinematic one, z'' plus alpha x r (head
offset r from the centre of gravity); the gravity component of the tilt is the static
horizontal-dynamic category (Weber ratio and direction, :func:`wmds.studies.static_disturbances`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wmds._errors import ParameterError
from wmds._lti import simulate
from wmds._results import Result, json_field
from wmds.design import Design
from wmds.studies._acceptable import vertical_params
from wmds.vertical import VerticalParams, horizontal_state_space, modes

STEP_DT_S = 5e-4
"""Sample step of the step responses, s [chosen: 24 samples per period of the rings' 83 Hz belt
modes; the input ramp is linear between samples, so the samples are exact]."""

DRIVE_DT_S = 1e-3
"""Sample step of the drive evaluation, s (the platform's acceleration interpolated linearly)."""

CRITERIA = ("translational acceleration", "rotational velocity", "rotational acceleration")
"""The three criteria, in the order of the ratios."""


@dataclass(frozen=True)
class TransientPeaks(Result):
    """Peaks at the head and their ratios to the thresholds (> 1: perceived).

    Attributes
    ----------
    translational_acceleration_max_mps2 : float, m/s^2
        Largest magnitude of the unfiltered translational acceleration at the head.
    rotational_velocity_max_radps : float, rad/s
        Largest magnitude of the pitch and roll rate.
    rotational_acceleration_max_radps2 : float, rad/s^2
        Largest magnitude of the pitch and roll acceleration.
    translational_ratio, rotational_velocity_ratio, rotational_acceleration_ratio : float
        Each peak over its threshold.
    limiting : str
        The criterion with the largest ratio (:data:`CRITERIA`).
    ok : bool
        All three ratios below 1.
    """

    translational_acceleration_max_mps2: float
    rotational_velocity_max_radps: float
    rotational_acceleration_max_radps2: float
    translational_ratio: float
    rotational_velocity_ratio: float
    rotational_acceleration_ratio: float
    limiting: str
    ok: bool


@dataclass(frozen=True)
class TransientStep(Result):
    """The acceleration step in its worst direction.

    Attributes
    ----------
    acceleration_mps2 : float, m/s^2
    rise_time_s : float, s
        Duration of the linear ramp from 0 to the acceleration.
    direction_deg : float, deg
        Worst direction in P (0: forward, 90: to the left).
    peaks : TransientPeaks
    static_tilt_deg : float, deg
        The new equilibrium's tilt (linearised tyres) in that direction.
    """

    acceleration_mps2: float
    rise_time_s: float
    direction_deg: float
    peaks: TransientPeaks
    static_tilt_deg: float


@dataclass(frozen=True)
class TransientDrive(Result):
    """Along a drive: the platform's horizontal acceleration through the same body.

    Attributes
    ----------
    duration_s : float, s
    peaks : TransientPeaks
    share_below_threshold : float
        Share of the time with all three criteria met.
    horizontal_acceleration_max_mps2 : float, m/s^2
        Largest horizontal acceleration of the platform in the drive.
    """

    duration_s: float
    peaks: TransientPeaks
    share_below_threshold: float
    horizontal_acceleration_max_mps2: float


@dataclass(frozen=True)
class TransientDisturbances(Result):
    """Result of :func:`transient_disturbances` (``wmds vertical transient``).

    Attributes
    ----------
    design, tyre : str
    concept : str
        "tyre-sprung" (the body on its tyres, the hexapod locked).
    translational_threshold_mps2, rotational_velocity_threshold_radps,
    rotational_acceleration_threshold_radps2 : float
        The design's thresholds.
    step : TransientStep
        The reference step in its worst direction.
    max_horizontal_accel_mps2 : float, m/s^2
        Largest horizontal acceleration, over all directions, whose step (same rise time) stays
        below all three thresholds.
    max_horizontal_accel_limiting : str
        The criterion that sets it.
    max_horizontal_accel_by_direction_mps2 : tuple of float, m/s^2
        The same per direction (``directions_deg``).
    directions_deg : tuple of float, deg
    drive : TransientDrive or None
        Along the drive (None, and left out of the JSON, without one).
    ok : bool
        The step and the drive (if any) stay below the thresholds.
    """

    design: str
    tyre: str = json_field(key="tire")
    concept: str
    translational_threshold_mps2: float
    rotational_velocity_threshold_radps: float
    rotational_acceleration_threshold_radps2: float
    step: TransientStep
    max_horizontal_accel_mps2: float
    max_horizontal_accel_limiting: str
    max_horizontal_accel_by_direction_mps2: tuple[float, ...]
    directions_deg: tuple[float, ...]
    drive: TransientDrive | None = json_field(omit_if_none=True)
    ok: bool

    def findings(self) -> list[str]:
        """The verdicts in words."""
        s, p = self.step, self.step.peaks
        worst = max(p.translational_ratio, p.rotational_velocity_ratio, p.rotational_acceleration_ratio)
        lines = [f"A {s.acceleration_mps2:g} m/s^2 step ({s.rise_time_s * 1e3:g} ms rise) "
                 + (f"stays below the thresholds (worst {p.limiting}, {worst:.2g} of it)." if p.ok else
                    f"exceeds the {p.limiting} threshold {worst:.3g} times (worst direction "
                    f"{s.direction_deg:g} deg).")
                 + f" Largest step below all thresholds: {self.max_horizontal_accel_mps2:.3g} m/s^2 "
                   f"({self.max_horizontal_accel_limiting})."]
        if self.drive is not None:
            d = self.drive
            lines.append(f"Along the drive ({d.duration_s / 60:.3g} min, up to {d.horizontal_acceleration_max_mps2:.3g} "
                         f"m/s^2) the criteria hold {d.share_below_threshold:.1%} of the time; worst "
                         f"{d.peaks.limiting}, {max(d.peaks.translational_ratio, d.peaks.rotational_velocity_ratio, d.peaks.rotational_acceleration_ratio):.3g} "
                         "times the threshold.")
        return lines


class _Body:
    """The linear body of a tyre choice: outputs per unit acceleration, head geometry, thresholds."""

    def __init__(self, design: Design, vp: VerticalParams):
        self.system = horizontal_state_space(vp, design.platform.cog_height_m)
        self.head = np.asarray(vp.head_position_m, float)
        th = design.perception
        self.thresholds = np.array([th.translational_acceleration_mps2, th.tilt_rate_radps,
                                    th.tilt_acceleration_radps2])
        a, b = self.system[0], self.system[1]
        self.static = -np.linalg.solve(a, b)[[1, 2], :]  # (theta, phi) per unit (a_x, a_y) at rest
        body = [m for m in modes(vp) if not m.name.startswith("belt")]
        self.decay_s = max(1.0 / (2.0 * math.pi * m.frequency_hz * max(m.damping_ratio, 1e-3)) for m in body)

    def magnitudes(self, y: np.ndarray) -> np.ndarray:
        """(..., 3): |translational acceleration at the head|, |(theta', phi')|, |(theta'', phi'')|
        from outputs (..., 5) = (z'', theta'', phi'', theta', phi')."""
        xh, yh, zh = self.head
        zdd, tdd, pdd, td, pd = (y[..., k] for k in range(5))
        ax, ay, az = tdd * zh, -pdd * zh, zdd + pdd * yh - tdd * xh
        return np.stack([np.sqrt(ax * ax + ay * ay + az * az), np.hypot(td, pd), np.hypot(tdd, pdd)], axis=-1)

    def peaks(self, mags: np.ndarray) -> TransientPeaks:
        """Peaks over time of magnitudes (n, 3)."""
        pk = mags.max(axis=0)
        r = pk / self.thresholds
        j = int(np.argmax(r))
        return TransientPeaks(float(pk[0]), float(pk[1]), float(pk[2]), float(r[0]), float(r[1]), float(r[2]),
                              CRITERIA[j], bool(np.all(r < 1.0)))


def _ramp(rise_time_s: float, duration_s: float, dt: float) -> np.ndarray:
    t = np.arange(int(round(duration_s / dt)) + 1) * dt
    return np.clip(t / rise_time_s, 0.0, 1.0) if rise_time_s > 0.0 else (t > 0.0).astype(float)


def _unit_responses(body: _Body, rise_time_s: float, duration_s: float | None):
    dur = duration_s if duration_s is not None else rise_time_s + min(20.0, max(1.0, 5.0 * body.decay_s))
    r = _ramp(rise_time_s, dur, STEP_DT_S)
    t = np.arange(r.size) * STEP_DT_S
    ux = np.column_stack([r, np.zeros_like(r)])
    return t, simulate(body.system, STEP_DT_S, ux), simulate(body.system, STEP_DT_S, ux[:, ::-1])


def transient_disturbances(design: Design, *, tyre: str = "design", acceleration_mps2: float = 2.0,
                           rise_time_s: float = 0.05, directions: int = 72, drive=None) -> TransientDisturbances:
    """Transient horizontal-dynamic disturbances of the tyre-sprung body (module docstring).

    Parameters
    ----------
    design : Design
    tyre : str
        A tyre choice of :func:`wmds.studies.vertical_params` (linearised at the static load).
    acceleration_mps2 : float, m/s^2
        Magnitude of the reference step (the thesis's estimate: 2 m/s^2).
    rise_time_s : float, s
        Its rise time, a linear ramp (the thesis's estimate: 50 ms; 0: a true step).
    directions : int
        Directions of the step checked, evenly over 360 deg.
    drive : PlatformResult, optional
        A platform run (``t_s``, ``a_x_mps2``, ``a_y_mps2`` in P, e.g. ``horizontal_run(...).platform``)
        to evaluate along.
    """
    if not (math.isfinite(acceleration_mps2) and acceleration_mps2 > 0.0):
        raise ParameterError(f"acceleration {acceleration_mps2!r} m/s^2: give a positive step")
    if not (math.isfinite(rise_time_s) and 0.0 <= rise_time_s <= 10.0):
        raise ParameterError(f"rise time {rise_time_s!r} s: give 0 ... 10 s")
    if not (isinstance(directions, int) and 1 <= directions <= 3600):
        raise ParameterError(f"directions {directions!r}: give 1 ... 3600")
    vp = vertical_params(design, tyre).linearised()
    body = _Body(design, vp)
    _, yx, yy = _unit_responses(body, rise_time_s, None)
    beta = np.arange(directions) * 2.0 * math.pi / directions
    ratios = np.empty((directions, 3))
    for k, b in enumerate(beta):
        mags = body.magnitudes(math.cos(b) * yx + math.sin(b) * yy)
        ratios[k] = mags.max(axis=0) / body.thresholds  # per unit acceleration
    worst = ratios.max(axis=1)
    k = int(np.argmax(worst))
    b = beta[k]
    a = float(acceleration_mps2)
    step_peaks = body.peaks(a * body.magnitudes(math.cos(b) * yx + math.sin(b) * yy))
    tilt = a * body.static @ np.array([math.cos(b), math.sin(b)])
    step = TransientStep(acceleration_mps2=a, rise_time_s=float(rise_time_s), direction_deg=math.degrees(b),
                         peaks=step_peaks, static_tilt_deg=math.degrees(float(np.hypot(*tilt))))
    a_max = 1.0 / worst
    drv = None if drive is None else _along(body, drive)
    return TransientDisturbances(
        design=design.name, tyre=tyre, concept="tyre-sprung",
        translational_threshold_mps2=float(body.thresholds[0]),
        rotational_velocity_threshold_radps=float(body.thresholds[1]),
        rotational_acceleration_threshold_radps2=float(body.thresholds[2]),
        step=step, max_horizontal_accel_mps2=float(a_max.min()),
        max_horizontal_accel_limiting=CRITERIA[int(np.argmax(ratios[int(np.argmin(a_max))]))],
        max_horizontal_accel_by_direction_mps2=tuple(float(v) for v in a_max),
        directions_deg=tuple(float(math.degrees(v)) for v in beta), drive=drv,
        ok=bool(step_peaks.ok and (drv is None or drv.peaks.ok)))


def _along(body: _Body, drive) -> TransientDrive:
    t = np.asarray(drive.t_s, float)
    if t.size < 2:
        raise ParameterError("the drive needs at least two samples")
    tt = np.arange(t[0], t[-1] + 0.5 * DRIVE_DT_S, DRIVE_DT_S)
    u = np.column_stack([np.interp(tt, t, np.asarray(drive["a_x_mps2"], float)),
                         np.interp(tt, t, np.asarray(drive["a_y_mps2"], float))])
    a_max = float(np.max(np.hypot(u[:, 0], u[:, 1])))
    u -= u[0]  # the body starts at rest in the equilibrium of the first sample
    mags = body.magnitudes(simulate(body.system, DRIVE_DT_S, u))
    ok = np.all(mags < body.thresholds, axis=1)
    return TransientDrive(duration_s=float(tt[-1] - tt[0]), peaks=body.peaks(mags),
                          share_below_threshold=float(np.mean(ok)), horizontal_acceleration_max_mps2=a_max)
