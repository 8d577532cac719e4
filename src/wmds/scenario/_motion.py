"""The virtual vehicle's motion: :class:`VehicleMotion`, its manoeuvre log and its file readers."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from wmds._errors import InputFileError, ParameterError
from wmds._io import atomic_path, check_time_vector, read_table
from wmds.scenario import _filters

#: Channels every motion has, with their units.
REQUIRED_CHANNELS: dict[str, str] = {
    "v_mps": "m/s",
    "a_x_mps2": "m/s^2",
    "a_y_mps2": "m/s^2",
    "yaw_rate_radps": "rad/s",
}
#: Optional channels, with their units (body frame for accelerations and rates, earth frame
#: for the path x, y, psi).
OPTIONAL_CHANNELS: dict[str, str] = {
    "a_z_mps2": "m/s^2",
    "roll_rate_radps": "rad/s",
    "pitch_rate_radps": "rad/s",
    "x_m": "m",
    "y_m": "m",
    "psi_rad": "rad",
}
CHANNELS: dict[str, str] = {**REQUIRED_CHANNELS, **OPTIONAL_CHANNELS}


@dataclasses.dataclass(frozen=True)
class Event:
    """One entry of a manoeuvre log.

    Attributes
    ----------
    kind : str
        ``"stop"`` (``value``: dwell at standstill, s), ``"turn-left"``/``"turn-right"``
        (90 deg at an intersection, ``value``: radius, m), ``"curve"`` (``value``: radius, m),
        ``"lane-change"`` (``value``: lateral offset, m, positive to the left),
        ``"roundabout"`` (``value``: circle radius, m), ``"speed-limit"`` (``value``: limit in
        force from ``t_start_s`` to ``t_end_s``, m/s), or a manoeuvre phase name.
    t_start_s, t_end_s : float, s
        Start and end of the event.
    value : float
        See ``kind``.
    detail : str
        Free text (e.g. ``"traffic light"``, ``"stop sign"``, ``"exit 2"``).
    """

    kind: str
    t_start_s: float
    t_end_s: float
    value: float = math.nan
    detail: str = ""


def _as_channel(name: str, x, n: int | None) -> NDArray[np.float64]:
    a = np.array(x, dtype=float, copy=True)
    if a.ndim != 1:
        raise ParameterError(f"VehicleMotion: channel {name} must be one-dimensional, got shape {a.shape}.")
    if n is not None and a.size != n:
        raise ParameterError(f"VehicleMotion: channel {name} has {a.size} samples, t_s has {n}.")
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"VehicleMotion: channel {name} holds NaN or infinite values.")
    a.setflags(write=False)
    return a


@dataclasses.dataclass(frozen=True, eq=False)
class VehicleMotion:
    """Motion of the virtual vehicle, body frame ISO 8855 (x forward, y left, z up).

    Attributes
    ----------
    t_s : ndarray, shape (n,), s
        Uniformly sampled, strictly increasing time.
    v_mps : ndarray, m/s
        Speed (magnitude of the velocity of the reference point).
    a_x_mps2, a_y_mps2 : ndarray, m/s^2
        Longitudinal and lateral acceleration of the reference point in the body frame
        (without gravity).
    yaw_rate_radps : ndarray, rad/s
        Yaw rate, positive to the left.
    a_z_mps2, roll_rate_radps, pitch_rate_radps : ndarray or None
        Optional vertical acceleration (m/s^2), roll and pitch rates (rad/s).
    x_m, y_m, psi_rad : ndarray or None
        Optional path in the earth frame: position (m) and heading (rad, continuous, not wrapped).
    events : tuple of Event or None
        Manoeuvre log when known (synthetic scenarios); ``None`` for measured drives.
    source : str
        What the motion is (e.g. ``"urban parcours seed 0"``, a file name).

    All arrays are read-only copies. The arrays must be finite and of equal length.
    """

    t_s: NDArray[np.float64]
    v_mps: NDArray[np.float64]
    a_x_mps2: NDArray[np.float64]
    a_y_mps2: NDArray[np.float64]
    yaw_rate_radps: NDArray[np.float64]
    a_z_mps2: NDArray[np.float64] | None = None
    roll_rate_radps: NDArray[np.float64] | None = None
    pitch_rate_radps: NDArray[np.float64] | None = None
    x_m: NDArray[np.float64] | None = None
    y_m: NDArray[np.float64] | None = None
    psi_rad: NDArray[np.float64] | None = None
    events: tuple[Event, ...] | None = None
    source: str = ""

    def __post_init__(self) -> None:
        t = _as_channel("t_s", self.t_s, None)
        try:
            check_time_vector(t, source="VehicleMotion.t_s")
        except InputFileError as exc:
            raise ParameterError(str(exc)) from None
        object.__setattr__(self, "t_s", t)
        for name in CHANNELS:
            value = getattr(self, name)
            if value is None:
                if name in REQUIRED_CHANNELS:
                    raise ParameterError(f"VehicleMotion: channel {name} is required.")
                continue
            object.__setattr__(self, name, _as_channel(name, value, t.size))
        if self.events is not None:
            object.__setattr__(self, "events", tuple(self.events))

    # ------------------------------------------------------------------ properties
    @property
    def dt_s(self) -> float:
        """Sample step, s."""
        return float((self.t_s[-1] - self.t_s[0]) / (self.t_s.size - 1))

    @property
    def sample_rate_hz(self) -> float:
        """Sample rate, Hz."""
        return 1.0 / self.dt_s

    @property
    def duration_s(self) -> float:
        """``t_s[-1] - t_s[0]``, s."""
        return float(self.t_s[-1] - self.t_s[0])

    @property
    def channel_names(self) -> tuple[str, ...]:
        """Names of the channels present (without ``t_s``)."""
        return tuple(n for n in CHANNELS if getattr(self, n) is not None)

    def channel(self, name: str) -> NDArray[np.float64]:
        """The channel ``name`` (``t_s`` or one of :data:`CHANNELS`), read-only."""
        if name == "t_s":
            return self.t_s
        if name not in CHANNELS:
            raise ParameterError(f"unknown channel {name!r}; known: t_s, {', '.join(CHANNELS)}.")
        value = getattr(self, name)
        if value is None:
            raise ParameterError(
                f"channel {name!r} is not in this motion; present: {', '.join(self.channel_names)}."
            )
        return value

    def _channels(self) -> dict[str, NDArray[np.float64]]:
        return {n: getattr(self, n) for n in self.channel_names}

    def _replace(self, t, channels, events="keep") -> VehicleMotion:
        ev = self.events if events == "keep" else events
        return VehicleMotion(t_s=t, **channels, events=ev, source=self.source)

    # ------------------------------------------------------------------ conversions
    def to_frame(self):
        """pandas DataFrame with column ``t_s`` and the present channels (names as attributes)."""
        import pandas as pd

        return pd.DataFrame({"t_s": self.t_s, **self._channels()})

    def write(self, path: str | os.PathLike) -> Path:
        """Write the channels to ``.csv`` or ``.parquet`` (by extension), atomically.

        The manoeuvre log is not written. Returns the path.
        """
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".csv", ".parquet", ".pq"):
            raise ParameterError(f"{path}: unknown file type '{path.suffix}'; use .csv or .parquet.")
        frame = self.to_frame()
        with atomic_path(path) as tmp:
            if suffix == ".csv":
                frame.to_csv(tmp, index=False, float_format="%.17g")
            else:
                frame.to_parquet(tmp, index=False)
        return path

    @classmethod
    def read(
        cls,
        path: str | os.PathLike,
        *,
        sample_rate_hz: float | None = 1000.0,
        cutoff_hz: float | None = None,
    ) -> VehicleMotion:
        """Read a drive from CSV or Parquet.

        The file holds ``t_s`` (s, strictly increasing, uniform step) and the channels
        ``v_mps, a_x_mps2, a_y_mps2, yaw_rate_radps`` (SI units, body frame ISO 8855); optional
        channels of :data:`CHANNELS` are kept, other columns ignored. Time is shifted to start
        at zero.

        Parameters
        ----------
        path : path-like
            ``.csv`` (header row) or ``.parquet``.
        sample_rate_hz : float or None, Hz
            Rate to resample to (anti-alias FIR low-pass when down-sampling, see
            :meth:`resample`); ``None`` keeps the file's rate.
        cutoff_hz : float, Hz, optional
            Zero-phase FIR low-pass applied to all channels after resampling (as measured
            accelerations carry road vibration); see :meth:`lowpass`.

        Raises
        ------
        InputFileError
            Unreadable file, missing channel, NaN, ragged rows, non-monotonic or non-uniform time.
        """
        path = Path(path)
        table = read_table(path, required=("t_s", *REQUIRED_CHANNELS), min_rows=2)
        t = table["t_s"]
        check_time_vector(t, source=f"{path}: column t_s")
        channels = {n: table[n] for n in CHANNELS if n in table}
        return _finish(t - t[0], channels, str(path), sample_rate_hz, cutoff_hz)

    # ------------------------------------------------------------------ processing
    def resample(self, rate_hz: float) -> VehicleMotion:
        """Resample to ``rate_hz`` (Hz).

        Down-sampling low-passes every channel first (zero-phase Kaiser FIR, pass band to
        0.4 x ``rate_hz``, at least 60 dB down from 0.45 x ``rate_hz``), then interpolates
        linearly; up-sampling uses a cubic spline. The log is kept.
        """
        t, ch = _filters.resample_uniform(self.t_s, self._channels(), float(rate_hz))
        return self._replace(t, ch)

    def lowpass(self, cutoff_hz: float, *, transition_hz: float | None = None) -> VehicleMotion:
        """Zero-phase FIR low-pass of all channels (Kaiser window, 60 dB stop band).

        Parameters
        ----------
        cutoff_hz : float, Hz
            -6 dB frequency.
        transition_hz : float, Hz, optional
            Transition width, default ``cutoff_hz / 2`` [chosen].
        """
        taps = _filters.fir_lowpass_taps(self.sample_rate_hz, float(cutoff_hz), transition_hz)
        ch = {n: _filters.fir_filter(x, taps) for n, x in self._channels().items()}
        return self._replace(self.t_s, ch)

    def slice(self, t0_s: float, t1_s: float) -> VehicleMotion:
        """The samples with ``t0_s <= t <= t1_s`` (time not shifted); events overlapping are kept."""
        keep = (self.t_s >= t0_s) & (self.t_s <= t1_s)
        if keep.sum() < 2:
            raise ParameterError(f"slice({t0_s!r}, {t1_s!r}) keeps fewer than two samples.")
        ch = {n: x[keep] for n, x in self._channels().items()}
        ev = None
        if self.events is not None:
            ev = tuple(e for e in self.events if e.t_end_s >= t0_s and e.t_start_s <= t1_s)
        return self._replace(self.t_s[keep], ch, events=ev)

    def __repr__(self) -> str:
        return (
            f"VehicleMotion({self.source!r}, {self.t_s.size} samples at {self.sample_rate_hz:g} Hz, "
            f"{self.duration_s:g} s, channels {', '.join(self.channel_names)})"
        )


def _finish(t, channels, source, sample_rate_hz, cutoff_hz) -> VehicleMotion:
    if "psi_rad" in channels:
        channels["psi_rad"] = np.unwrap(channels["psi_rad"])
    try:
        if sample_rate_hz is not None:
            t, channels = _filters.resample_uniform(t, channels, float(sample_rate_hz))
        motion = VehicleMotion(t_s=t, **channels, source=source)
        if cutoff_hz is not None:
            motion = motion.lowpass(float(cutoff_hz))
    except ParameterError as exc:
        raise InputFileError(f"{source}: {exc}") from None
    return motion


def read_mdf(
    path: str | os.PathLike,
    channel_map: Mapping[str, str | tuple[str, float]],
    *,
    sample_rate_hz: float | None = 1000.0,
    cutoff_hz: float | None = None,
) -> VehicleMotion:
    """Read a drive from an ASAM MDF4 file (needs the optional extra ``wmds[mdf]``: asammdf).

    Parameters
    ----------
    path : path-like
        ``.mf4``/``.mdf`` file.
    channel_map : mapping
        wmds channel name (``v_mps``, ``a_x_mps2``, ...) -> MDF channel name, or -> ``(MDF name,
        factor)`` to convert to SI (e.g. ``("VehSpd", 1 / 3.6)`` for km/h). The four required
        channels must be mapped. All channels are interpolated onto a common raster at the
        step of the fastest mapped channel.
    sample_rate_hz, cutoff_hz
        As in :meth:`VehicleMotion.read`.

    Raises
    ------
    InputFileError
        asammdf missing, unreadable file, a mapped channel not in the file, NaNs.
    """
    path = Path(path)
    missing = [c for c in REQUIRED_CHANNELS if c not in channel_map]
    unknown = [c for c in channel_map if c not in CHANNELS]
    if missing or unknown:
        raise ParameterError(
            "channel_map: " + "; ".join(
                ([f"map the required channel(s) {', '.join(missing)}"] if missing else [])
                + ([f"unknown wmds channel(s) {', '.join(unknown)}; known: {', '.join(CHANNELS)}"] if unknown else [])
            ) + "."
        )
    try:
        import asammdf  # noqa: F401
    except ImportError:
        raise InputFileError(
            f"{path}: reading MDF4 needs asammdf; install the optional extra: python -m pip install 'wmds[mdf]'"
        ) from None
    if not path.exists():
        raise InputFileError(f"{path}: file not found; check the path.")
    spec = {k: (v, 1.0) if isinstance(v, str) else (str(v[0]), float(v[1])) for k, v in channel_map.items()}
    try:
        mdf = asammdf.MDF(str(path))
        signals = {}
        for name, (mdf_name, factor) in spec.items():
            sig = mdf.get(mdf_name)
            signals[name] = (np.asarray(sig.timestamps, float), np.asarray(sig.samples, float) * factor)
    except Exception as exc:  # asammdf raises many types (MdfException, KeyError, OSError)
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputFileError(f"{path}: cannot read the MDF channels ({first}); check channel_map.") from None
    t0 = max(ts[0] for ts, _ in signals.values())
    t1 = min(ts[-1] for ts, _ in signals.values())
    step = min(float(np.median(np.diff(ts))) for ts, _ in signals.values())
    if not (t1 > t0 and step > 0):
        raise InputFileError(f"{path}: the mapped channels do not overlap in time.")
    t = t0 + np.arange(int(np.floor((t1 - t0) / step)) + 1) * step
    channels = {}
    for name, (ts, xs) in signals.items():
        if np.any(np.diff(ts) <= 0):
            raise InputFileError(f"{path}: time of channel {spec[name][0]} does not increase strictly.")
        if not np.all(np.isfinite(xs)):
            raise InputFileError(f"{path}: channel {spec[name][0]} holds NaN or infinite values.")
        channels[name] = np.interp(t, ts, xs)
    return _finish(t - t[0], channels, str(path), sample_rate_hz, cutoff_hz)
