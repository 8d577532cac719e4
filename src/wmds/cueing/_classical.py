"""Classical washout MCA (the baseline for hexapod-only simulators) and the frequency gap."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal

from wmds._errors import ParameterError
from wmds.cueing._ideal import McaResult, _check_inputs, _events
from wmds.cueing._kernels import rate_limited_step
from wmds.design import G, PerceptionThresholds


@dataclass(frozen=True)
class ClassicalMcaParams:
    """Parameters of the classical washout MCA ([chosen] textbook values, Reid & Nahon style).

    Attributes
    ----------
    scale : float, -
        Scaling of the horizontal accelerations.
    highpass_natural_frequency_radps : float, rad/s
        Second-order translational high-pass (then integrated twice to position), [chosen] 1.0.
    highpass_damping_ratio : float, -
        [chosen] 1.0.
    tilt_lowpass_natural_frequency_radps : float, rad/s
        Second-order low-pass of the tilt-coordination channel, [chosen] 2.0.
    tilt_lowpass_damping_ratio : float, -
        [chosen] 1.0.
    yaw_scale : float, -
        Scaling of the yaw rate.
    yaw_highpass_time_constant_s : float, s
        First-order high-pass of the yaw rate, [chosen] 2.0.
    """

    scale: float = 0.5
    highpass_natural_frequency_radps: float = 1.0
    highpass_damping_ratio: float = 1.0
    tilt_lowpass_natural_frequency_radps: float = 2.0
    tilt_lowpass_damping_ratio: float = 1.0
    yaw_scale: float = 1.0
    yaw_highpass_time_constant_s: float = 2.0

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(f"{name} = {value!r}: must be a positive number")


def classical_mca(
    t_s: ArrayLike,
    a_x_mps2: ArrayLike,
    a_y_mps2: ArrayLike,
    yaw_rate_radps: ArrayLike,
    *,
    params: ClassicalMcaParams | None = None,
    thresholds: PerceptionThresholds | None = None,
) -> McaResult:
    """Classical washout MCA: high-passed translation, tilt coordination, high-passed yaw.

    Channels: ``a_ref_*`` (scaled demand), ``a_cmd_*`` (high-passed translational
    acceleration), ``v_*``, ``x_m``, ``y_m`` (motion-base velocity and excursion, in the
    simulator frame), ``tilt_*`` (rate-limited tilt coordination), ``yaw_rate_radps``
    (high-passed), ``f_head_*`` and ``f_error_*``. The summary reports the excursion the
    hexapod needs.
    """
    p = params or ClassicalMcaParams()
    th = thresholds or PerceptionThresholds()
    t, ax, ay, r = _check_inputs(t_s, a_x_mps2, a_y_mps2, yaw_rate_radps)
    dt = float(t[1] - t[0])
    fs = 1.0 / dt
    wh, zh = p.highpass_natural_frequency_radps, p.highpass_damping_ratio
    hp = signal.bilinear([1.0, 0.0, 0.0], [1.0, 2 * zh * wh, wh * wh], fs)
    wl, zl = p.tilt_lowpass_natural_frequency_radps, p.tilt_lowpass_damping_ratio
    lp = signal.bilinear([wl * wl], [1.0, 2 * zl * wl, wl * wl], fs)
    yhp = signal.bilinear([p.yaw_highpass_time_constant_s, 0.0], [p.yaw_highpass_time_constant_s, 1.0], fs)
    ch: dict[str, np.ndarray] = {}
    for axis, a in (("x", ax), ("y", ay)):
        ref = p.scale * a
        acmd = signal.lfilter(*hp, ref)
        vel = np.cumsum(acmd) * dt
        target = np.clip(np.arcsin(np.clip(signal.lfilter(*lp, ref) / G, -1, 1)), -th.tilt_max_rad, th.tilt_max_rad)
        tilt = np.empty_like(target)
        rate = np.empty_like(target)
        x, xd = 0.0, 0.0
        for k in range(target.size):  # the rate limiter is cheap; the hot loop of the WMDS MCA is numba
            x, xd = rate_limited_step(target[k], x, xd, th.tilt_rate_radps, th.tilt_acceleration_radps2, dt)
            tilt[k], rate[k] = x, xd
        ch[f"a_ref_{axis}_mps2"] = ref
        ch[f"a_cmd_{axis}_mps2"] = acmd
        ch[f"v_{axis}_mps"] = vel
        ch[f"{axis}_m"] = np.cumsum(vel) * dt
        ch[f"tilt_{axis}_rad"] = tilt
        ch[f"tilt_rate_{axis}_radps"] = rate
    ch["yaw_rate_radps"] = signal.lfilter(*yhp, p.yaw_scale * r)
    # small-angle-exact specific force in the tilted cockpit (no platform yaw excursion here)
    ct, st = np.cos(ch["tilt_x_rad"]), np.sin(ch["tilt_x_rad"])
    fx = ct * ch["a_cmd_x_mps2"] + st * G
    f1z = -st * ch["a_cmd_x_mps2"] + ct * G
    fy = np.cos(ch["tilt_y_rad"]) * ch["a_cmd_y_mps2"] + np.sin(ch["tilt_y_rad"]) * f1z
    ch["f_head_x_mps2"], ch["f_head_y_mps2"] = fx, fy
    ch["f_error_x_mps2"] = fx - ch["a_ref_x_mps2"]
    ch["f_error_y_mps2"] = fy - ch["a_ref_y_mps2"]
    err = np.hypot(ch["f_error_x_mps2"], ch["f_error_y_mps2"])
    rate_max = np.maximum(np.abs(ch["tilt_rate_x_radps"]), np.abs(ch["tilt_rate_y_radps"]))
    summary = {
        "scale": p.scale,
        "tracking_rms_mps2": float(np.sqrt(np.mean(err**2))),
        "max_excursion_x_m": float(np.ptp(ch["x_m"])),
        "max_excursion_y_m": float(np.ptp(ch["y_m"])),
        "max_tilt_rad": float(np.hypot(ch["tilt_x_rad"], ch["tilt_y_rad"]).max()),
        "threshold_violations": {
            "tilt_rate": _events(rate_max > th.tilt_rate_radps * (1 + 1e-6) + 1e-9, dt),
        },
    }
    return McaResult(t, ch, summary)


def frequency_gap(amplitude_mps2: float, workspace_m: float, tilt_rate_max_radps: float = math.radians(6.0),
                  g: float = G) -> dict[str, float | bool]:
    """Frequency gap of a simulator for a harmonic acceleration (feasibility thesis).

    A harmonic acceleration of amplitude â and frequency f needs the excursion â/(2 pi f)^2;
    translation can render it for f >= f_l = sqrt(â / x_max) / (2 pi). Tilt at the rate limit
    can render it for f <= f_u = g theta_dot_max / (2 pi â) (tilt amplitude â/g times 2 pi f
    must stay below the rate limit). The gap closes when f_l <= f_u, i.e. when
    x_max >= â^3 / (g^2 theta_dot_max^2).

    Parameters
    ----------
    amplitude_mps2 : float, m/s^2
    workspace_m : float, m
        Translational excursion available (half stroke).
    tilt_rate_max_radps : float, rad/s
    g : float, m/s^2

    Returns
    -------
    dict
        ``f_lower_hz`` (translation limit), ``f_upper_hz`` (tilt limit), ``gap_hz``
        (f_l - f_u, > 0 means a gap), ``closed``, ``workspace_needed_m``.
    """
    a, x, rate = float(amplitude_mps2), float(workspace_m), float(tilt_rate_max_radps)
    for name, value in (("amplitude_mps2", a), ("workspace_m", x), ("tilt_rate_max_radps", rate)):
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(f"{name} = {value!r}: must be a positive number")
    f_l = math.sqrt(a / x) / (2 * math.pi)
    f_u = g * rate / (2 * math.pi * a)
    return {
        "f_lower_hz": f_l,
        "f_upper_hz": f_u,
        "gap_hz": f_l - f_u,
        "closed": f_l <= f_u,
        "workspace_needed_m": a**3 / (g * g * rate * rate),
    }
