"""Applying a frequency weighting to a time signal: whole records and stateful stepping."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal as _signal

from wmds._errors import ParameterError
from wmds.perception._metrics import _as_signal
from wmds.perception._weighting import _check_fs, weighting_parameters, weighting_response, weighting_sos

WEIGHT_METHODS: tuple[str, ...] = ("iir", "fft")


class WeightingFilter:
    """Stateful digital ISO 8041-1 weighting filter (see :func:`weighting_sos`).

    The parameters (name, sample rate, sections) are fixed at construction; the only state is
    the filter memory, kept between :meth:`step` calls so that filtering a signal chunk by chunk
    gives the same output as filtering it in one pass.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`, case-insensitive.
    fs_hz : float, Hz
        Sample rate of the signals to be filtered.

    Attributes
    ----------
    name : str
        Canonical weighting name (``"Wk"``, ...).
    fs_hz : float, Hz
        Sample rate.
    sos : ndarray, shape (n_sections, 6)
        Second-order sections (a copy; see :func:`weighting_sos`).

    Examples
    --------
    >>> import numpy as np
    >>> a_z = np.sin(2 * np.pi * 5.0 * np.arange(2000) / 1000.0)
    >>> f = WeightingFilter("Wk", 1000.0)
    >>> y = np.concatenate([f.step(a_z[:700]), f.step(a_z[700:])])
    >>> bool(np.allclose(y, f.simulate(a_z)))
    True
    """

    def __init__(self, name: str, fs_hz: float) -> None:
        self.name = weighting_parameters(name).name
        self.fs_hz = _check_fs(fs_hz)
        self._sos = weighting_sos(self.name, self.fs_hz)
        self._zi = np.zeros((self._sos.shape[0], 2))

    @property
    def sos(self) -> NDArray[np.float64]:
        """Second-order sections, shape (n_sections, 6) (a copy)."""
        return self._sos.copy()

    def __repr__(self) -> str:
        return f"WeightingFilter({self.name!r}, fs_hz={self.fs_hz:g})"

    def reset(self, initial_value: float = 0.0) -> None:
        """Reset the memory to the steady state of a constant input ``initial_value``.

        ``0`` (default) means the signal was zero before the next sample; another value means it
        had been constant at that value for a long time, so a constant offset (e.g. gravity in a
        vertical acceleration) starts without a transient.
        """
        x0 = float(initial_value)
        if not np.isfinite(x0):
            raise ParameterError(f"initial_value: must be finite, got {initial_value!r}.")
        self._zi = _signal.sosfilt_zi(self._sos) * x0 if x0 != 0.0 else np.zeros((self._sos.shape[0], 2))

    def step(self, chunk: ArrayLike) -> NDArray[np.float64]:
        """Filter the next chunk of samples, continuing from the stored memory.

        Parameters
        ----------
        chunk : array_like, shape (m,)
            Next samples of the unweighted signal (m/s^2 or rad/s^2); may be empty.

        Returns
        -------
        ndarray, shape (m,)
            Weighted samples, same unit.
        """
        x = np.asarray(chunk, dtype=float)
        if x.ndim != 1:
            raise ParameterError(f"chunk: expected a 1-D array of samples, got shape {x.shape}.")
        if x.size == 0:
            return x.copy()
        x = _as_signal(x, "chunk")
        y, self._zi = _signal.sosfilt(self._sos, x, zi=self._zi)
        return y

    def simulate(self, signal: ArrayLike) -> NDArray[np.float64]:
        """Filter a whole signal from zero memory (the stored memory is neither used nor changed).

        Parameters
        ----------
        signal : array_like, shape (n,)
            Unweighted signal (m/s^2 or rad/s^2).

        Returns
        -------
        ndarray, shape (n,)
            Weighted signal, same unit.
        """
        x = _as_signal(signal, "signal")
        return _signal.sosfilt(self._sos, x)


def weight(signal: ArrayLike, fs_hz: float, name: str, *, method: str = "iir") -> NDArray[np.float64]:
    """Apply an ISO 8041-1 frequency weighting to a sampled signal.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Unweighted signal: translational acceleration in m/s^2, or rotational acceleration in
        rad/s^2 for We.
    fs_hz : float, Hz
        Sample rate.
    name : str
        One of :data:`WEIGHTINGS`, case-insensitive.
    method : {"iir", "fft"}
        ``"iir"``: causal digital filter of :func:`weighting_sos` from zero memory (like a
        measuring instrument; inside the ISO 8041-1 tolerances over :func:`weighting_band`).
        ``"fft"``: exact frequency-domain application of the analog response,
        ``irfft(H(j 2 pi f_k) * rfft(signal))``; it treats the record as one period of a
        periodic signal, so the end wraps onto the start (zero-pad the record, or use whole
        periods, if that matters).

    Returns
    -------
    ndarray, shape (n,)
        Weighted signal, same unit as ``signal``.

    Raises
    ------
    ParameterError
        Unknown weighting or method, bad sample rate, or a signal that is not a finite 1-D
        array.
    """
    x = _as_signal(signal, "signal")
    fs = _check_fs(fs_hz)
    if method == "iir":
        return _signal.sosfilt(weighting_sos(name, fs), x)
    if method == "fft":
        f = np.fft.rfftfreq(x.size, d=1.0 / fs)
        return np.fft.irfft(np.fft.rfft(x) * weighting_response(name, f), n=x.size)
    raise ParameterError(f"method: unknown weighting method {method!r}; use one of {WEIGHT_METHODS}.")
