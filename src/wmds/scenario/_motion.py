"""The virtual vehicle's motion: :class:`VehicleMotion`, its manoeuvre log and its file readers."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ChannelError, InputFileError, ParameterError
from wmds._io import check_time_vector, read_table
from wmds._signals import Signals
from wmds._validate import increasing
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

#: Longest time step of a measured log that the readers bridge by linear interpolation, s
#: [chosen]: twice the 100 ms of the slowest CAN messages and phone logs, so their ordinary
#: steps pass and a dropped message or a logging pause does not. Over a step h linear
#: interpolation is off by at most h^2/8 max|x''|: for a 0.5 Hz component 5 % of its amplitude
#: at h = 0.2 s, 1.2 % at the usual 0.1 s.
MAX_GAP_S = 0.2

_CSV_GAP_HINT = ("raise max_gap_s (CLI: --max-gap-s) to interpolate across it, or cut the log there "
                 "and read the parts separately.")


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


def _channel_property(name: str, unit: str) -> property:
    def get(self: VehicleMotion) -> NDArray[np.float64] | None:
        return self.channels.get(name)

    get.__doc__ = f"Channel ``{name}`` ({unit}), read-only; None when the motion does not have it."
    return property(get)


@dataclasses.dataclass(frozen=True, eq=False, init=False, repr=False)
class VehicleMotion(Signals):
    """Motion of the virtual vehicle, body frame ISO 8855 (x forward, y left, z up): a
    :class:`~wmds._signals.Signals` container of the channels :data:`CHANNELS` with attribute
    access, a manoeuvre log and a source.

    Parameters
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

    All arrays are read-only copies; they must be finite and of equal length. Channels read as
    attributes (``motion.a_x_mps2``, None when absent) or by name (``motion["a_x_mps2"]``).
    """

    events: tuple[Event, ...] | None = None
    source: str = ""

    def __init__(self, t_s, v_mps=None, a_x_mps2=None, a_y_mps2=None, yaw_rate_radps=None, a_z_mps2=None,
                 roll_rate_radps=None, pitch_rate_radps=None, x_m=None, y_m=None, psi_rad=None, *,
                 events=None, source: str = "") -> None:
        given = {"v_mps": v_mps, "a_x_mps2": a_x_mps2, "a_y_mps2": a_y_mps2, "yaw_rate_radps": yaw_rate_radps,
                 "a_z_mps2": a_z_mps2, "roll_rate_radps": roll_rate_radps, "pitch_rate_radps": pitch_rate_radps,
                 "x_m": x_m, "y_m": y_m, "psi_rad": psi_rad}
        t = _as_channel("t_s", t_s, None)
        try:
            check_time_vector(t, source="VehicleMotion.t_s")
        except InputFileError as exc:
            raise ParameterError(str(exc)) from None
        channels = {}
        for name in CHANNELS:
            value = given[name]
            if value is None:
                if name in REQUIRED_CHANNELS:
                    raise ParameterError(f"VehicleMotion: channel {name} is required.")
                continue
            channels[name] = _as_channel(name, value, t.size)
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "events", None if events is None else tuple(events))
        object.__setattr__(self, "source", str(source))

    v_mps = _channel_property("v_mps", "m/s")
    a_x_mps2 = _channel_property("a_x_mps2", "m/s^2")
    a_y_mps2 = _channel_property("a_y_mps2", "m/s^2")
    yaw_rate_radps = _channel_property("yaw_rate_radps", "rad/s")
    a_z_mps2 = _channel_property("a_z_mps2", "m/s^2")
    roll_rate_radps = _channel_property("roll_rate_radps", "rad/s")
    pitch_rate_radps = _channel_property("pitch_rate_radps", "rad/s")
    x_m = _channel_property("x_m", "m")
    y_m = _channel_property("y_m", "m")
    psi_rad = _channel_property("psi_rad", "rad")

    # ------------------------------------------------------------------ properties
    @property
    def channel_names(self) -> tuple[str, ...]:
        """Names of the channels present (without ``t_s``), in the order of :data:`CHANNELS`."""
        return tuple(self.channels)

    def channel(self, name: str) -> NDArray[np.float64]:
        """The channel ``name`` (``t_s`` or one of :data:`CHANNELS`), read-only.

        Raises
        ------
        ChannelError
            (a ``ParameterError``) for a name that is not a motion channel or not in this motion.
        """
        if name != "t_s" and name not in CHANNELS:
            raise ChannelError(f"unknown channel {name!r}; known: t_s, {', '.join(CHANNELS)}.")
        if name != "t_s" and name not in self.channels:
            raise ChannelError(f"channel {name!r} is not in this motion; present: {', '.join(self.channel_names)}.")
        return self[name]

    def _replace(self, t, channels, events="keep") -> VehicleMotion:
        ev = self.events if events == "keep" else events
        return VehicleMotion(t_s=t, **channels, events=ev, source=self.source)

    # ------------------------------------------------------------------ conversions
    # to_frame() and write() come from Signals: a ``t_s`` column, then the present channels (the
    # manoeuvre log is not written).

    @classmethod
    def read(
        cls,
        path: str | os.PathLike,
        *,
        sample_rate_hz: float | None = 1000.0,
        cutoff_hz: float | None = None,
        resample_irregular: bool = False,
        max_gap_s: float | None = MAX_GAP_S,
    ) -> VehicleMotion:
        """Read a drive from CSV or Parquet.

        The file holds ``t_s`` (s, strictly increasing) and the channels ``v_mps, a_x_mps2,
        a_y_mps2, yaw_rate_radps`` (SI units, body frame ISO 8855: ``a_y`` positive to the left,
        yaw rate positive counter-clockwise seen from above); optional channels of
        :data:`CHANNELS` are kept, other columns ignored. Time is shifted to start at zero.

        Time must be uniform within 1 % of the median step, or, with ``resample_irregular``,
        it may be irregular (CAN and phone logs): then every channel is interpolated linearly
        onto a uniform grid at the median step (the function :func:`read_mdf` uses), no step
        longer than ``max_gap_s`` allowed. A uniform file reads the same either way.

        Parameters
        ----------
        path : path-like
            ``.csv`` (header row) or ``.parquet``.
        sample_rate_hz : float or None, Hz
            Rate to resample to (anti-alias FIR low-pass when down-sampling, see
            :meth:`resample`); ``None`` keeps the file's rate (the median step's).
        cutoff_hz : float, Hz, optional
            Zero-phase FIR low-pass applied to all channels after resampling (as measured
            accelerations carry road vibration); see :meth:`lowpass`.
        resample_irregular : bool
            Accept irregular time steps and interpolate (default ``False``: refuse them with a
            message naming this option, so that no log is interpolated without being asked).
        max_gap_s : float or None, s
            With ``resample_irregular``: longest step that is bridged, default
            :data:`MAX_GAP_S` = 0.2 s [chosen]; ``None``: no limit.

        Raises
        ------
        InputFileError
            Unreadable file, missing channel, NaN, ragged rows, non-monotonic time, non-uniform
            time (without ``resample_irregular``), a step longer than ``max_gap_s``.
        """
        path = Path(path)
        table = read_table(path, required=("t_s", *REQUIRED_CHANNELS), min_rows=2)
        t = table["t_s"]
        label = f"{path}: column t_s"
        channels = {n: table[n] for n in CHANNELS if n in table}
        _filters.check_max_gap(max_gap_s)
        try:
            check_time_vector(t, source=label)
        except InputFileError:
            increasing(t, name=label, error=InputFileError)  # NaN, too short, not increasing: as before
            steps = np.diff(t)
            if not resample_irregular:
                raise InputFileError(
                    f"{label}: time steps are irregular ({steps.min():.6g} to {steps.max():.6g} s, median "
                    f"{np.median(steps):.6g} s); pass resample_irregular=True (CLI: --resample-irregular) to "
                    "interpolate it linearly onto a uniform grid at the median step"
                    + ("." if max_gap_s is None else f", bridging steps up to max_gap_s = {max_gap_s:g} s.")
                ) from None
            if "psi_rad" in channels:  # unwrap before interpolating across a +-pi jump
                channels["psi_rad"] = np.unwrap(channels["psi_rad"])
            grid, channels = _filters.interpolate_to_grid(
                {n: (t, x) for n, x in channels.items()}, labels={n: ("column t_s", f"column {n}") for n in channels},
                source=str(path), max_gap_s=max_gap_s, gap_hint=_CSV_GAP_HINT)
            t = grid
        return _finish(t - t[0], channels, str(path), sample_rate_hz, cutoff_hz)

    # ------------------------------------------------------------------ processing
    def resample(self, rate_hz: float) -> VehicleMotion:
        """Resample to ``rate_hz`` (Hz).

        Down-sampling low-passes every channel first (zero-phase Kaiser FIR, pass band to
        0.4 x ``rate_hz``, at least 60 dB down from 0.45 x ``rate_hz``), then interpolates
        linearly; up-sampling uses a cubic spline. The log is kept.
        """
        t, ch = _filters.resample_uniform(self.t_s, self.channels, float(rate_hz))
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
        ch = {n: _filters.fir_filter(x, taps) for n, x in self.channels.items()}
        return self._replace(self.t_s, ch)

    def slice(self, t0_s: float, t1_s: float) -> VehicleMotion:
        """The samples with ``t0_s <= t <= t1_s`` (time not shifted); events overlapping are kept."""
        keep = (self.t_s >= t0_s) & (self.t_s <= t1_s)
        if keep.sum() < 2:
            raise ParameterError(f"slice({t0_s!r}, {t1_s!r}) keeps fewer than two samples.")
        ch = {n: x[keep] for n, x in self.channels.items()}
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
    max_gap_s: float | None = MAX_GAP_S,
) -> VehicleMotion:
    """Read a drive from an ASAM MDF4 file (needs the optional extra ``wmds[mdf]``: asammdf).

    Parameters
    ----------
    path : path-like
        ``.mf4``/``.mdf`` file.
    channel_map : mapping
        wmds channel name (``v_mps``, ``a_x_mps2``, ...) -> MDF channel name, or -> ``(MDF name,
        factor)`` to convert to SI (e.g. ``("VehSpd", 1 / 3.6)`` for km/h). The four required
        channels must be mapped. All channels are interpolated linearly onto a common raster
        at the step of the fastest mapped channel (as :meth:`VehicleMotion.read` does with
        ``resample_irregular=True``).
    sample_rate_hz, cutoff_hz
        As in :meth:`VehicleMotion.read`.
    max_gap_s : float or None, s
        Longest time step of a mapped channel that is bridged, default :data:`MAX_GAP_S` =
        0.2 s [chosen]; ``None``: no limit (a slow channel, e.g. 1 Hz GPS, needs a larger one).

    Raises
    ------
    InputFileError
        asammdf missing, unreadable file, a mapped channel not in the file, NaNs, a step longer
        than ``max_gap_s``.
    """
    path = Path(path)
    _filters.check_max_gap(max_gap_s)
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
    if "psi_rad" in signals and np.all(np.isfinite(signals["psi_rad"][1])):  # unwrap before interpolating
        signals["psi_rad"] = (signals["psi_rad"][0], np.unwrap(signals["psi_rad"][1]))
    labels = {n: (f"time of channel {spec[n][0]}", f"channel {spec[n][0]}") for n in signals}
    t, channels = _filters.interpolate_to_grid(
        signals, labels=labels, source=str(path), max_gap_s=max_gap_s,
        gap_hint="pass a larger max_gap_s to read_mdf to interpolate across it, or cut the log there.")
    return _finish(t - t[0], channels, str(path), sample_rate_hz, cutoff_hz)
