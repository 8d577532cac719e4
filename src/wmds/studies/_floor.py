"""Overview of a driving floor: its spectrum against the ISO 8608 classes and its depth gauge."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wmds import surface

#: Default floor of the main job [chosen]: a very good hall floor, ISO 8608 class A mean
#: (Phi_h(1 rad/m) = 1 cm^3, waviness 2). Override with ``floor_overview(roughness_m3=...)``.
DEFAULT_FLOOR_ROUGHNESS_M3 = 1.0e-6
DEFAULT_FLOOR_WAVINESS = 2.0


@dataclass(frozen=True)
class FloorOverview:
    """What the report shows about a floor.

    Attributes
    ----------
    roughness_coefficient_m3, waviness : float
        The floor's specified spectrum, Phi_h(1 rad/m) in m^3 and w.
    iso8608_class : str
        Class of the specified spectrum.
    cut_analyses : tuple of surface.ProfileAnalysis
        Spectrum estimates of straight cuts through the generated 2-D floor.
    omega_radpm, phi_estimated_m3 : ndarray
        Estimated PSD averaged over the cuts, for plotting (rad/m, m^3).
    cut_roughness_m3 : ndarray
        Roughness coefficient estimated from each cut separately, m^3.
    cut_directions_deg : ndarray, deg
        Direction of each cut.
    depth_gauge_windows_m : ndarray, m
        Chord depth gauge of every window along all cuts together.
    relation : surface.DepthGaugeRelation
        Monte-Carlo relation depth gauge <-> roughness coefficient.
    window_x_m, window_y_m, window_z_m : ndarray
        A small window of the floor for a map.
    """

    roughness_coefficient_m3: float
    waviness: float
    seed: int
    iso8608_class: str
    cut_analyses: tuple
    omega_radpm: np.ndarray
    phi_estimated_m3: np.ndarray
    cut_roughness_m3: np.ndarray
    cut_directions_deg: np.ndarray
    depth_gauge_windows_m: np.ndarray
    relation: object
    window_x_m: np.ndarray
    window_y_m: np.ndarray
    window_z_m: np.ndarray

    @property
    def estimated_roughness_m3(self) -> float:
        """Median over the cuts of the estimated roughness coefficient, m^3."""
        return float(np.median(self.cut_roughness_m3))

    @property
    def estimated_waviness(self) -> float:
        """Median over the cuts of the estimated waviness."""
        return float(np.median([a.waviness for a in self.cut_analyses]))


def floor_overview(
    *,
    roughness_m3: float = DEFAULT_FLOOR_ROUGHNESS_M3,
    waviness: float = DEFAULT_FLOOR_WAVINESS,
    seed: int = 1,
    cut_length_m: float = 200.0,
    dx_m: float = 0.01,
    directions_deg: tuple[float, ...] = (0.0, 90.0, 45.0, 135.0, 30.0, 120.0),
    depth_gauge_length_m: float = 4.0,
) -> FloorOverview:
    """Generate the floor, cut it in several directions, estimate its spectrum and depth gauge.

    Parameters
    ----------
    roughness_m3 : float, m^3
        Roughness coefficient Phi_h(1 rad/m) of the floor.
    waviness : float
        Waviness w.
    seed : int
        Seed of the floor's random phases.
    cut_length_m, dx_m : float, m
        Length and sample spacing of each straight cut.
    directions_deg : tuple of float, deg
        Directions of the cuts (through the area's origin, offset so they do not share points).
    depth_gauge_length_m : float, m
        Distance of the depth gauge's measuring points.
    """
    field = surface.SurfaceField(roughness_m3, waviness, seed=seed, omega_max=np.pi / dx_m)
    s = np.arange(int(round(cut_length_m / dx_m))) * dx_m
    analyses, depth_windows = [], []
    for k, deg in enumerate(directions_deg):
        ang = np.radians(deg)
        x0, y0 = -0.5 * cut_length_m * np.cos(ang) + 3.0 * k, -0.5 * cut_length_m * np.sin(ang) - 2.0 * k
        z = field.height(x0 + s * np.cos(ang), y0 + s * np.sin(ang))
        analyses.append(surface.analyze_profile(s, z))
        depth_windows.append(surface.depth_gauge(z, dx_m, length_m=depth_gauge_length_m).depths_m)
    omega = analyses[0].omega
    phi_mean = np.mean([a.phi for a in analyses], axis=0)
    windows = np.concatenate(depth_windows)
    windows = windows[np.isfinite(windows)]
    wx = np.arange(0.0, 10.0, 0.02)
    window = field.window(wx, wx)
    return FloorOverview(
        roughness_coefficient_m3=roughness_m3,
        waviness=waviness,
        seed=seed,
        iso8608_class=surface.iso8608_class(roughness_m3, waviness),
        cut_analyses=tuple(analyses),
        omega_radpm=omega,
        phi_estimated_m3=phi_mean,
        cut_roughness_m3=np.array([a.roughness_coefficient_m3 for a in analyses]),
        cut_directions_deg=np.asarray(directions_deg, float),
        depth_gauge_windows_m=windows,
        relation=surface.depth_gauge_relation(length_m=depth_gauge_length_m),
        window_x_m=wx,
        window_y_m=wx,
        window_z_m=window,
    )

