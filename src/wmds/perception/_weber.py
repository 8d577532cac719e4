"""Weber ratio and direction deviation of the horizontal acceleration felt by the driver."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError


def _array(x: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected numbers (m/s^2).") from None
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name}: values must be finite.")
    return a


def _vectors(x: ArrayLike, name: str) -> NDArray[np.float64]:
    a = _array(x, name)
    if a.ndim == 0 or a.shape[-1] != 2:
        raise ParameterError(
            f"{name}: expected horizontal vectors with a last axis of length 2 "
            "(a_x, a_y in m/s^2), "
            f"got shape {a.shape}."
        )
    return a


def weber_ratio(
    a_perceived: ArrayLike,
    a_reference: ArrayLike,
    *,
    weber_coefficient: float = 0.1,
    absolute_threshold_mps2: float = 0.17,
    vectors: bool = False,
) -> float | NDArray[np.float64]:
    """Deviation of a felt acceleration from the intended one, in just-noticeable differences.

    ``W = |a_perceived - a_reference| / (k |a_reference| + a_th)``.

    Weber's law ``dI/I = k`` alone would make any deviation noticeable as the reference tends to
    zero; adding the absolute threshold ``a_th`` to the just-noticeable difference keeps the
    ratio finite there. ``W < 1``: the deviation is not noticed; ``W = 1``: just noticeable.

    Parameters
    ----------
    a_perceived, a_reference : array_like, m/s^2
        Felt and intended acceleration, broadcast against each other. With ``vectors=False``
        (default) they are signed scalars (e.g. one axis, or magnitudes); with ``vectors=True``
        their last axis holds horizontal vectors ``(a_x, a_y)``, ``|.|`` is the Euclidean norm and
        ``|a_perceived - a_reference|`` the magnitude of the vector difference.
    weber_coefficient : float, -
        Weber fraction ``k`` of the JND of horizontal acceleration magnitude, 0.1 (theses;
        ``PerceptionThresholds.weber_coefficient``).
    absolute_threshold_mps2 : float, m/s^2
        Absolute perception threshold ``a_th``, [chosen] 0.17 (literature value;
        ``PerceptionThresholds.translational_acceleration_mps2``).
    vectors : bool
        Treat the last axis as ``(a_x, a_y)`` components.

    Returns
    -------
    float or ndarray, -
        Weber ratio (float for scalar inputs).

    Raises
    ------
    ParameterError
        Negative coefficient, non-positive threshold, non-finite values, or ``vectors=True``
        with a last axis that is not of length 2.
    """
    k = float(weber_coefficient)
    a_th = float(absolute_threshold_mps2)
    if not math.isfinite(k) or k < 0.0:
        raise ParameterError(
            f"weber_coefficient: must be finite and >= 0, got {weber_coefficient!r}."
        )
    if not math.isfinite(a_th) or a_th <= 0.0:
        raise ParameterError(
            f"absolute_threshold_mps2: must be positive (m/s^2), got {absolute_threshold_mps2!r}; "
            "it keeps the ratio finite at zero reference."
        )
    if vectors:
        p = _vectors(a_perceived, "a_perceived")
        r = _vectors(a_reference, "a_reference")
        delta = np.linalg.norm(p - r, axis=-1)
        ref = np.linalg.norm(r, axis=-1)
        ref = np.broadcast_to(ref, delta.shape)
    else:
        p = _array(a_perceived, "a_perceived")
        r = _array(a_reference, "a_reference")
        delta = np.abs(p - r)
        ref = np.abs(r)
    w = delta / (k * ref + a_th)
    return float(w) if np.ndim(w) == 0 else w


def direction_deviation(
    a_perceived_xy: ArrayLike, a_reference_xy: ArrayLike
) -> float | NDArray[np.float64]:
    """Angle between the felt and the intended horizontal acceleration vectors.

    ``atan2(|p x r|, p . r)`` (robust form of ``arccos(p.r / (|p||r|))``), in ``[0, pi]``.

    Parameters
    ----------
    a_perceived_xy, a_reference_xy : array_like, shape (..., 2), m/s^2
        Horizontal vectors ``(a_x, a_y)``, broadcast against each other.

    Returns
    -------
    float or ndarray, rad
        Angle in ``[0, pi]``; NaN where either vector is zero (no direction defined). Compare
        with ``PerceptionThresholds.direction_jnd_rad`` (6 deg).
    """
    p = _vectors(a_perceived_xy, "a_perceived_xy")
    r = _vectors(a_reference_xy, "a_reference_xy")
    cross = p[..., 0] * r[..., 1] - p[..., 1] * r[..., 0]
    dot = p[..., 0] * r[..., 0] + p[..., 1] * r[..., 1]
    angle = np.arctan2(np.abs(cross), dot)
    zero = (np.hypot(p[..., 0], p[..., 1]) == 0.0) | (np.hypot(r[..., 0], r[..., 1]) == 0.0)
    angle = np.where(zero, np.nan, angle)
    return float(angle) if np.ndim(angle) == 0 else angle
