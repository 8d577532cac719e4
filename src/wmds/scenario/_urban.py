"""Synthetic representative urban parcours (03-scenario-cueing.md).

Route: a seeded sequence of blocks (straight, intersection with or without a 90 deg turn,
curve, lane change, roundabout) whose curvature is piecewise linear in arc length (clothoid
transitions), so lateral jerk stays finite. Speed: a forward-backward pass on a 0.1 m
arc-length grid under the speed limit in force, the lateral-acceleration and lateral-jerk caps
of the curvature, stops with dwell times, and acceleration/braking limits; then a centred
moving average in time whose length bounds the longitudinal jerk. Motion: kinematic point mass
along the path, ``a_x = dv/dt``, ``a_y = v^2 kappa``, ``r = v kappa``.

Why the moving average keeps every limit (continuous-time argument; the discrete one is the
same with sums): the smoothed speed at time t is the mean of the raw speed over the window
[t - T/2, t + T/2]; the raw speed there is below the cap *eroded* (minimum-filtered) by the
distance travelled in T, which is below the cap at the smoothed position. A mean of values in
[-d, a] stays in [-d, a], and its derivative is (a(t+T/2) - a(t-T/2)) / T, at most
(a_max + d_max) / T in magnitude. A stop with dwell D + T stands still exactly for D.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError
from wmds.scenario import _kernels
from wmds.scenario._motion import Event, VehicleMotion
from wmds.scenario._path import Path, PathBuilder, motion_channels

KMH = 1.0 / 3.6


@dataclasses.dataclass(frozen=True)
class UrbanParams:
    """Parameters of :func:`urban_parcours`. Ranges ``(low, high)`` are drawn uniformly.

    Driver limits (sources: naturalistic-driving and comfort literature put typical urban
    longitudinal accelerations at about 1-2 m/s^2, comfortable decelerations at 2-3 m/s^2 and
    lateral accelerations mostly below 2-3 m/s^2; the exact values below are [chosen] within
    those bands, see docs/scenario.md):

    Attributes
    ----------
    speed_limits_mps : tuple of float, m/s
        The two urban limits, 30 and 50 km/h (German urban limits).
    share_30 : float
        Probability that a stretch after an intersection is a 30 km/h zone, 0.3 [chosen].
    desired_speed_factor : (float, float)
        Driver's cruise speed as a fraction of the limit, (0.85, 1.0) [chosen]; never above it.
    accel_mps2 : (float, float), m/s^2
        Acceleration from standstill and after curves, drawn per stop-to-stop stretch,
        (1.0, 2.0) [chosen, NDS band].
    decel_mps2 : (float, float), m/s^2
        Normal braking, drawn per stretch, (1.5, 2.5) [chosen, comfortable band].
    hard_brake_mps2 : float, m/s^2
        Occasional harder braking, 3.5 [chosen].
    hard_brake_probability : float
        Share of stretches braked hard, 0.1 [chosen].
    lateral_accel_max_mps2 : float, m/s^2
        Cap of v^2 kappa, 2.5 [chosen, NDS band].
    jerk_max_mps3 : float, m/s^3
        Bound on |da_x/dt|; sets the smoothing window T = (a_max + d_max) / jerk_max,
        2.5 [chosen; comfort literature quotes about 1-3 m/s^3 for normal driving].
    lateral_jerk_max_mps3 : float, m/s^3
        Cap of the path term v^3 |dkappa/ds| of the lateral jerk, 2.0 [chosen]. The full
        lateral jerk is ``2 v a_x kappa + v^3 dkappa/ds``; the first term is bounded by
        ``2 |a_x| |r|`` (documented exception to the jerk bound).
    straight_m : (float, float), m
        Length of the straight between two blocks, (40, 200) [chosen; urban block lengths].
    slowdown_probability : float
        Probability of a slow-down on a straight (traffic ahead, pedestrians, parked cars),
        0.35 [chosen].
    slowdown_factor : (float, float)
        Speed during a slow-down as a fraction of the desired speed, (0.2, 0.7) [chosen].
    slowdown_m : (float, float), m
        Length of the slow stretch, (10, 40) [chosen].
    block_weights : dict
        Relative frequency of the blocks after each straight [chosen]:
        intersection 0.45, curve 0.25, lane change 0.2, roundabout 0.1. The third block is
        always a roundabout, so every parcours longer than a few minutes has one.
    light_share, sign_share : float
        Of the intersections: traffic lights 0.6, stop signs 0.2, the rest right of way
        (no stop) [chosen].
    red_probability : float
        Probability to stop at a light, 0.6 [chosen].
    red_dwell_s : (float, float), s
        Standstill at a red light, (5, 50) [chosen; typical urban signal cycles 60-90 s].
    sign_dwell_s : (float, float), s
        Standstill at a stop sign, (1, 3) [chosen].
    yield_probability : float
        Probability to stop before entering a roundabout, 0.3 [chosen]; dwell (1, 4) s.
    turn_probability : float
        Probability to turn 90 deg at an intersection, 0.5 [chosen]; left or right equally.
    right_turn_radius_m, left_turn_radius_m : (float, float), m
        Radii of 90 deg turns, (6, 12) and (10, 20) [chosen within the spec's 6-20 m].
    clothoid_fraction : float
        Heading change of each clothoid as a fraction of a turn's angle, 0.25 [chosen].
    curve_angle_deg : (float, float), deg
        Heading change of open-road curves, (10, 60) [chosen].
    curve_radius_m : (float, float), m
        (40, 200) [chosen].
    lane_change_m : (float, float), m
        Length of a lane change, (60, 110) [chosen; about 4-8 s at 50 km/h].
    lane_width_m : float, m
        Lateral offset of a lane change, 3.25 [chosen; German urban lanes 3.0-3.5 m].
    roundabout_radius_m : (float, float), m
        Circle radius, (12, 20) [chosen; single-lane urban roundabouts].
    roundabout_deflection_deg : float, deg
        Right-hand entry and exit deflection, 60 [chosen].
    grid_m : float, m
        Arc-length step of the speed profile, 0.1 [chosen].
    standstill_mps : float, m/s
        Speed below which a sample counts as standstill in the statistics, 0.1 [chosen].
    """

    speed_limits_mps: tuple[float, float] = (30.0 * KMH, 50.0 * KMH)
    share_30: float = 0.3
    desired_speed_factor: tuple[float, float] = (0.85, 1.0)
    accel_mps2: tuple[float, float] = (1.0, 2.0)
    decel_mps2: tuple[float, float] = (1.5, 2.5)
    hard_brake_mps2: float = 3.5
    hard_brake_probability: float = 0.1
    lateral_accel_max_mps2: float = 2.5
    jerk_max_mps3: float = 2.5
    lateral_jerk_max_mps3: float = 2.0
    straight_m: tuple[float, float] = (40.0, 200.0)
    slowdown_probability: float = 0.35
    slowdown_factor: tuple[float, float] = (0.2, 0.7)
    slowdown_m: tuple[float, float] = (10.0, 40.0)
    block_weights: tuple[tuple[str, float], ...] = (
        ("intersection", 0.45), ("curve", 0.25), ("lane-change", 0.2), ("roundabout", 0.1),
    )
    light_share: float = 0.6
    sign_share: float = 0.2
    red_probability: float = 0.6
    red_dwell_s: tuple[float, float] = (5.0, 50.0)
    sign_dwell_s: tuple[float, float] = (1.0, 3.0)
    yield_probability: float = 0.3
    yield_dwell_s: tuple[float, float] = (1.0, 4.0)
    turn_probability: float = 0.5
    right_turn_radius_m: tuple[float, float] = (6.0, 12.0)
    left_turn_radius_m: tuple[float, float] = (10.0, 20.0)
    clothoid_fraction: float = 0.25
    curve_angle_deg: tuple[float, float] = (10.0, 60.0)
    curve_radius_m: tuple[float, float] = (40.0, 200.0)
    lane_change_m: tuple[float, float] = (60.0, 110.0)
    lane_width_m: float = 3.25
    roundabout_radius_m: tuple[float, float] = (12.0, 20.0)
    roundabout_deflection_deg: float = 60.0
    grid_m: float = 0.1
    standstill_mps: float = 0.1

    def __post_init__(self) -> None:
        positive = ("hard_brake_mps2", "lateral_accel_max_mps2", "jerk_max_mps3",
                    "lateral_jerk_max_mps3", "lane_width_m", "grid_m", "standstill_mps")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ParameterError(f"UrbanParams.{name} = {getattr(self, name)!r} must be positive.")
        for name in ("share_30", "hard_brake_probability", "slowdown_probability", "light_share", "sign_share",
                     "red_probability", "yield_probability", "turn_probability"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ParameterError(f"UrbanParams.{name} = {getattr(self, name)!r} must lie in [0, 1].")
        if self.light_share + self.sign_share > 1.0:
            raise ParameterError("UrbanParams: light_share + sign_share must not exceed 1.")
        if not 0.0 < self.clothoid_fraction <= 0.5:
            raise ParameterError("UrbanParams.clothoid_fraction must lie in (0, 0.5].")
        for name in ("desired_speed_factor", "slowdown_factor", "slowdown_m", "accel_mps2", "decel_mps2", "straight_m", "red_dwell_s",
                     "sign_dwell_s", "yield_dwell_s", "right_turn_radius_m", "left_turn_radius_m",
                     "curve_angle_deg", "curve_radius_m", "lane_change_m", "roundabout_radius_m"):
            lo, hi = getattr(self, name)
            if not (0.0 < lo <= hi):
                raise ParameterError(f"UrbanParams.{name} = {(lo, hi)!r} must be a range 0 < low <= high.")
        if self.desired_speed_factor[1] > 1.0:
            raise ParameterError("UrbanParams.desired_speed_factor must not exceed 1 (never above the limit).")
        if min(self.speed_limits_mps) <= 0:
            raise ParameterError("UrbanParams.speed_limits_mps must be positive.")
        if not all(w >= 0 for _, w in self.block_weights) or sum(w for _, w in self.block_weights) <= 0:
            raise ParameterError("UrbanParams.block_weights must be non-negative with a positive sum.")
        known = {"intersection", "curve", "lane-change", "roundabout"}
        bad = [k for k, _ in self.block_weights if k not in known]
        if bad:
            raise ParameterError(f"UrbanParams.block_weights: unknown block(s) {bad}; known: {sorted(known)}.")

    @property
    def smoothing_window_s(self) -> float:
        """Moving-average length T = (max acceleration + max deceleration) / jerk_max, s."""
        d_max = max(self.decel_mps2[1], self.hard_brake_mps2)
        return (self.accel_mps2[1] + d_max) / self.jerk_max_mps3


# ---------------------------------------------------------------------------- route
class _Route:
    """Route under construction: path knots, stops, speed zones and the s-based log."""

    def __init__(self, p: UrbanParams, rng: np.random.Generator) -> None:
        self.p = p
        self.rng = rng
        self.b = PathBuilder()
        self.stops: list[tuple[float, float, str]] = []  # (s, dwell, detail)
        self.zones: list[tuple[float, float, float]] = []  # (s_start, limit, desired)
        self.slowdowns: list[tuple[float, float, float]] = []  # (s0, s1, factor)
        self.log: list[tuple[str, float, float, float, str]] = []  # kind, s0, s1, value, detail
        self.lane = 0
        self.blocks = 0
        self._new_zone()

    def _u(self, rng_pair) -> float:
        return float(self.rng.uniform(*rng_pair))

    def _len(self, x: float) -> float:
        g = self.p.grid_m
        return max(round(x / g), 1) * g

    def _new_zone(self) -> None:
        lo, hi = self.p.speed_limits_mps
        limit = lo if self.rng.random() < self.p.share_30 else hi
        self.zones.append((self.b.length, limit, limit * self._u(self.p.desired_speed_factor)))

    def _turn(self, angle, radius, kind, detail) -> None:
        clo = self._len(2.0 * self.p.clothoid_fraction * abs(angle) * radius)
        s0 = self.b.length
        self.b.turn(angle, radius, clo)
        self.log.append((kind, s0, self.b.length, radius, detail))

    def add_block(self) -> None:
        p, rng = self.p, self.rng
        length = self._len(self._u(p.straight_m))
        if rng.random() < p.slowdown_probability:
            slow = min(self._len(self._u(p.slowdown_m)), length)
            s0 = self.b.length + 0.5 * (length - slow)
            f = self._u(p.slowdown_factor)
            self.slowdowns.append((s0, s0 + slow, f))
            self.log.append(("slow-down", s0, s0 + slow, f, ""))
        self.b.hold(length)
        self.blocks += 1
        if self.blocks == 3:
            kind = "roundabout"
        else:
            names = [k for k, _ in p.block_weights]
            w = np.array([w for _, w in p.block_weights], float)
            kind = names[int(rng.choice(len(names), p=w / w.sum()))]
        if kind == "intersection":
            u = rng.random()
            if u < p.light_share:
                detail = "traffic light"
                if rng.random() < p.red_probability:
                    self.stops.append((self.b.length, self._u(p.red_dwell_s), detail))
            elif u < p.light_share + p.sign_share:
                detail = "stop sign"
                self.stops.append((self.b.length, self._u(p.sign_dwell_s), detail))
            else:
                detail = "right of way"
            self.b.hold(self._len(3.0))  # stop line to the conflict area
            if rng.random() < p.turn_probability:
                if rng.random() < 0.5:
                    self._turn(math.pi / 2, self._u(p.left_turn_radius_m), "turn-left", detail)
                else:
                    self._turn(-math.pi / 2, self._u(p.right_turn_radius_m), "turn-right", detail)
                self.lane = 0
            else:
                self.b.hold(self._len(15.0))  # cross the intersection
            self._new_zone()
        elif kind == "curve":
            angle = math.radians(self._u(p.curve_angle_deg)) * (1 if rng.random() < 0.5 else -1)
            self._turn(angle, self._u(p.curve_radius_m), "curve", "left" if angle > 0 else "right")
        elif kind == "lane-change":
            L = self._len(self._u(p.lane_change_m) / 4.0) * 4.0
            w = p.lane_width_m if self.lane == 0 else -p.lane_width_m
            km = 8.0 * w / (L * L)  # small-angle: offset = kappa_max L^2 / 8
            s0 = self.b.length
            self.b.ramp(L / 4, km).ramp(L / 4, 0.0).ramp(L / 4, -km).ramp(L / 4, 0.0)
            self.lane = 1 - self.lane
            self.log.append(("lane-change", s0, self.b.length, w, "left" if w > 0 else "right"))
        else:  # roundabout
            if rng.random() < p.yield_probability:
                self.stops.append((self.b.length, self._u(p.yield_dwell_s), "roundabout yield"))
            exit_no = int(rng.integers(1, 4))
            defl = math.radians(p.roundabout_deflection_deg)
            rc = self._u(p.roundabout_radius_m)
            re = self._u(p.roundabout_radius_m)
            circle = math.radians(90.0 * exit_no) - defl
            s0 = self.b.length
            for angle, r in ((-defl, re), (circle, rc), (-defl, re)):
                clo = self._len(2.0 * p.clothoid_fraction * abs(angle) * r)
                self.b.turn(angle, r, clo)
            self.log.append(("roundabout", s0, self.b.length, rc, f"exit {exit_no}"))
            self.lane = 0
            self._new_zone()


def _cell_max(knot_s, values, n_cells, g, *, on_segments: bool) -> NDArray[np.float64]:
    """Max over each grid cell [k g, (k+1) g] of |kappa| (knot values) or |dkappa/ds| (segments)."""
    out = np.zeros(n_cells)
    for j in range(knot_s.size - 1):
        s0, s1 = knot_s[j], knot_s[j + 1]
        c0 = min(int(math.floor(s0 / g)), n_cells - 1)
        c1 = min(max(int(math.ceil(s1 / g)), c0 + 1), n_cells)
        val = values[j] if on_segments else max(abs(values[j]), abs(values[j + 1]))
        seg = out[c0:c1]
        np.maximum(seg, val, out=seg)
    return out


def urban_parcours(
    minutes: float = 60.0,
    *,
    seed: int,
    sample_rate_hz: float = 1000.0,
    params: UrbanParams | None = None,
) -> VehicleMotion:
    """Synthetic representative urban parcours (seeded, reproducible).

    Parameters
    ----------
    minutes : float, min
        Duration, exactly (the last sample is at ``60 * minutes`` s); at least 0.5.
    seed : int
        Seed of the random route and driver (numpy ``default_rng``).
    sample_rate_hz : float, Hz
        Output rate (default 1 kHz).
    params : UrbanParams, optional
        Route and driver parameters; defaults documented in :class:`UrbanParams`.

    Returns
    -------
    VehicleMotion
        ``v_mps, a_x_mps2, a_y_mps2, yaw_rate_radps`` (body frame) and the earth-frame path
        ``x_m, y_m, psi_rad``; ``events`` holds the manoeuvre log (stops with their exact
        standstill intervals, turns, curves, lane changes, roundabouts, speed-limit zones).
        It starts and ends at standstill.
    """
    p = UrbanParams() if params is None else params
    if not (np.isfinite(minutes) and minutes >= 0.5):
        raise ParameterError(f"minutes = {minutes!r} must be at least 0.5.")
    if not (np.isfinite(sample_rate_hz) and 1.0 <= sample_rate_hz <= 1e5):
        raise ParameterError(f"sample_rate_hz = {sample_rate_hz!r} must lie between 1 and 1e5 Hz.")
    rng = np.random.default_rng(seed)
    dt = 1.0 / sample_rate_hz
    duration = 60.0 * minutes
    n_samples = int(round(duration * sample_rate_hz)) + 1
    n_win = int(math.ceil(p.smoothing_window_s / dt)) | 1
    t_win = n_win * dt
    g = p.grid_m
    v_top = max(p.speed_limits_mps)

    route = _Route(p, rng)
    target_len = duration * v_top * 0.8 + 200.0
    while True:
        while route.b.length < target_len:
            route.add_block()
        route.b.hold(g)  # a last cell after the last knot
        s_knots, k_knots = route.b.knots()
        n_nodes = int(math.floor(s_knots[-1] / g)) + 1
        n_cells = n_nodes - 1
        # ---- caps per cell: lateral acceleration and path term of lateral jerk
        kap_cell = _cell_max(s_knots, k_knots, n_cells, g, on_segments=False)
        slope = np.abs(np.diff(k_knots)) / np.maximum(np.diff(s_knots), 1e-300)
        slope[np.diff(s_knots) <= 0] = 0.0
        q_cell = _cell_max(s_knots, slope, n_cells, g, on_segments=True)
        with np.errstate(divide="ignore"):
            cap_cell = np.minimum(np.sqrt(p.lateral_accel_max_mps2 / kap_cell),
                                  np.cbrt(p.lateral_jerk_max_mps3 / q_cell))
        # ---- speed zones per node (the driver's desired speed, itself at most the limit)
        s_nodes = np.arange(n_nodes) * g
        z_s = np.array([z[0] for z in route.zones])
        z_desired = np.array([z[2] for z in route.zones])
        zi = np.searchsorted(z_s, s_nodes, side="right") - 1
        want = z_desired[zi]
        for s0, s1, f in route.slowdowns:
            want[int(math.floor(s0 / g)) : int(math.ceil(s1 / g)) + 1] *= f
        cap_cell = np.minimum(cap_cell, np.minimum(want[:-1], want[1:]))
        cap = np.minimum(np.concatenate([[cap_cell[0]], cap_cell]), np.concatenate([cap_cell, [cap_cell[-1]]]))
        cap = np.minimum(cap, v_top)
        # ---- erosion by the distance covered within one smoothing window (+ one cell)
        from scipy.ndimage import minimum_filter1d

        half = int(math.ceil((v_top * t_win) / g)) + 1
        cap = minimum_filter1d(cap, size=2 * half + 1, mode="nearest")
        # ---- stops, acceleration and braking per stop-to-stop stretch
        dwell = np.zeros(n_nodes)
        dwell[0] = t_win
        stop_nodes = [min(int(round(s / g)), n_nodes - 1) for s, _, _ in route.stops]
        acc = np.empty(n_nodes)
        dec = np.empty(n_nodes)
        bounds = [0, *stop_nodes, n_nodes]
        for i in range(len(bounds) - 1):
            lo_, hi_ = bounds[i], bounds[i + 1]
            acc[lo_:hi_ + 1] = rng.uniform(*p.accel_mps2)
            hard = rng.random() < p.hard_brake_probability
            dec[max(lo_ - 0, 0):hi_ + 1] = p.hard_brake_mps2 if hard else rng.uniform(*p.decel_mps2)
        cap[0] = 0.0
        for (s, d, _), k in zip(route.stops, stop_nodes):
            cap[k] = 0.0
            dwell[k] = d + t_win

        def arrival(end: int) -> tuple[float, NDArray[np.float64]]:
            c = cap[: end + 1].copy()
            c[end] = 0.0
            v = _kernels.speed_profile(c, g, acc[: end + 1], dec[: end + 1])
            t = _kernels.node_times(v, g, dwell[: end + 1])
            return float(t[-1]), v

        latest = duration - t_win
        if arrival(n_nodes - 1)[0] > latest:
            break
        target_len *= 1.5
    lo, hi = 2, n_nodes - 1  # arrival(lo) <= latest < arrival(hi)
    if arrival(lo)[0] > latest:
        raise ParameterError(f"minutes = {minutes!r} is too short for a parcours.")
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if arrival(mid)[0] <= latest:
            lo = mid
        else:
            hi = mid
    end = lo
    _, v_nodes = arrival(end)
    v_raw, s_raw = _kernels.sample_profile(v_nodes, g, dwell[: end + 1], dt, n_samples)
    v = _kernels.moving_average(v_raw, n_win)
    s = _kernels.moving_average(s_raw, n_win)
    s = np.maximum.accumulate(s)
    a = np.gradient(v, dt)
    t = np.arange(n_samples) * dt

    s_end = end * g
    path = Path(s_knots, k_knots, ds_m=g)
    ch = motion_channels(path, s, v, a)

    # ---- manoeuvre log in time
    def time_at(s_query: float) -> float:
        i = int(np.searchsorted(s, s_query - 1e-9))
        return float(t[min(i, n_samples - 1)])

    events: list[Event] = []
    zero = v == 0.0
    edges = np.flatnonzero(np.diff(zero.astype(np.int8)))
    run_start = np.concatenate([[0] if zero[0] else [], edges[~zero[edges]] + 1]).astype(int)
    run_end = np.concatenate([edges[zero[edges]], [n_samples - 1] if zero[-1] else []]).astype(int)
    for (s_stop, d, detail), k in zip(route.stops, stop_nodes):
        if k >= end:
            continue
        i = int(np.searchsorted(s, k * g - 1e-6))
        r = int(np.searchsorted(run_end, i))
        if r < run_start.size and run_start[r] <= i + n_win:
            # value: the drawn dwell; t_start..t_end: the samples at exact standstill
            events.append(Event("stop", float(t[run_start[r]]), float(t[run_end[r]]), d, detail))
    events.append(Event("stop", time_at(s_end), float(t[-1]), float(t[-1]) - time_at(s_end), "end"))
    for kind, s0, s1, value, detail in route.log:
        if s1 <= s_end:
            events.append(Event(kind, time_at(s0), time_at(s1), value, detail))
    for j, (z0, limit, _) in enumerate(route.zones):
        if z0 >= s_end:
            break
        z1 = route.zones[j + 1][0] if j + 1 < len(route.zones) else s_end
        events.append(Event("speed-limit", time_at(z0), time_at(min(z1, s_end)), limit,
                            f"{round(limit * 3.6):d} km/h"))
    events.sort(key=lambda e: (e.t_start_s, e.kind))
    return VehicleMotion(t_s=t, **ch, events=tuple(events), source=f"urban parcours, seed {seed}, {minutes:g} min")
