"""Benchmark of the 2-D surface generators; prints one JSON object.

Lazy multi-scale field (wmds.surface.SurfaceField, default band 2 pi/100 m ... 2 pi/0.02 m):
three wheel tracks (triangle side 2.3 m) of a platform driving a serpentine over a
300 m x 300 m area, sampled every 1 cm of travel (first pass: tiles generated; second pass
over the same ground: tiles from the cache), and the generation rate of rectangular windows
at 1 cm. Baseline: one whole-area FFT (generate_surface_fft) of 20 m x 20 m at 1 cm in the
same process, and its memory per grid point extrapolated to 300 m x 300 m.

    /work/venv/bin/python benchmarks/surface.py [--lines 4] [--window 20]
    /work/venv/bin/python benchmarks/surface.py --accuracy     # Monte-Carlo PSD/coherence errors
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import resource
import time
import tracemalloc

import numpy as np

from wmds.surface import SurfaceField, generate_surface_fft, track_coherence, wheel_track_heights

WHEELS = np.array([[1.328, 0.0], [-0.664, 1.15], [-0.664, -1.15]])  # m, platform frame


def serpentine(lines: int, side: float, spacing: float, ds: float) -> tuple[np.ndarray, ...]:
    """Pose (x, y, psi) every ds metres along a serpentine of `lines` passes across the area."""
    xs, ys = [], []
    for i in range(lines):
        s = np.arange(0.0, side, ds)
        x = s if i % 2 == 0 else side - s
        y = np.full_like(s, 10.0 + i * spacing) + 3.0 * np.sin(2 * math.pi * s / 37.0)  # weaving
        xs.append(x)
        ys.append(y)
    x = np.concatenate(xs)
    y = np.concatenate(ys)
    psi = np.unwrap(np.arctan2(np.gradient(y), np.gradient(x)))
    return x, y, psi


def phi_band(om: np.ndarray, kmin: float, kmax: float, phi0: float) -> np.ndarray:
    """Cut PSD of the isotropic w = 2 field band-limited to kmin <= |k| <= kmax (Abel projection)."""
    up = np.sqrt(np.clip(1 - (om / kmax) ** 2, 0, None))
    lo = np.sqrt(np.clip(1 - (om / kmin) ** 2, 0, None))
    with np.errstate(divide="ignore"):
        return phi0 / om**2 * (up - lo)


def accuracy(seed: int) -> dict[str, object]:
    """Monte-Carlo PSD and coherence errors of the default lazy field (about 1-2 minutes)."""
    from scipy import signal

    phi0 = 1e-6
    field = SurfaceField(phi0, seed=seed)
    kmin, kmax = field.omega_min, field.omega_max
    ds, length, nper, n_cuts = 0.01, 2000.0, 2**16, 10
    s = np.arange(0.0, length, ds)
    var_w = (4.0 / 3.0) * np.pi**2 / (nper * ds) ** 2  # Hann smoothing, 2nd-order bias
    decades = [(0.1, 1.0), (1.0, 10.0), (10.0, 100.0), (100.0, kmax / 2)]
    res: dict[str, object] = {"seed": seed, "cuts_per_direction": n_cuts, "cut_length_m": length,
                              "spacing_m": ds, "welch_nperseg": nper}
    z_all = []
    for name, (ux, uy) in {"x": (1.0, 0.0), "diagonal": (math.sqrt(0.5), math.sqrt(0.5))}.items():
        per_cut = []
        for i in range(n_cuts):
            off = 150.0 * i  # > 100 m: independent at omega_min
            z = field.height(-uy * off + ux * s, 3000.0 + ux * off + uy * s)
            z_all.append(z)
            fr, p = signal.welch(z, fs=1 / ds, nperseg=nper, detrend=False)
            per_cut.append(p[1:] / (2 * np.pi))
        om = 2 * np.pi * fr[1:]
        theory = phi_band(om, kmin, kmax, phi0)
        expected = theory + 0.5 * np.gradient(np.gradient(theory, om), om) * var_w
        ratios = np.array(per_cut) / expected
        rows = []
        for lo, hi in decades:
            sel = (om >= lo) & (om < hi)
            m = ratios[:, sel].mean(axis=1)
            rows.append({"omega_rad_m": [lo, hi], "level_error": float(m.mean() - 1),
                         "std_error_of_mean": float(m.std(ddof=1) / math.sqrt(n_cuts))})
        sel = (om >= 0.1) & (om < kmax / 4)
        slope = np.polyfit(np.log(om[sel]), np.log(np.mean(per_cut, axis=0)[sel]), 1)[0]
        slope_th = np.polyfit(np.log(om[sel]), np.log(theory[sel]), 1)[0]
        res[f"psd_{name}"] = {"decades": rows, "slope": float(slope), "slope_theory_band_limited": float(slope_th)}
    z = np.concatenate(z_all)
    res["variance_ratio_sample_over_band_integral"] = float(np.mean(z**2) / (math.pi / 2 * phi0 * (1 / kmin - 1 / kmax)))
    res["variance_ratio_method_over_band_integral"] = field.variance_m2 / (math.pi / 2 * phi0 * (1 / kmin - 1 / kmax))

    # coherence of parallel tracks
    s = np.arange(0.0, 400.0, ds)
    nper_c = 2**14
    coh = {}
    for b in (0.5, 2.3):
        s11 = s22 = s12 = 0.0
        for i in range(16):
            y0 = -4000.0 + 150.0 * i
            z1, z2 = field.height(s, y0), field.height(s, y0 + b)
            fr, a = signal.welch(z1, fs=1 / ds, nperseg=nper_c)
            _, c = signal.welch(z2, fs=1 / ds, nperseg=nper_c)
            _, x = signal.csd(z1, z2, fs=1 / ds, nperseg=nper_c)
            s11, s22, s12 = s11 + a, s22 + c, s12 + x.real
        om = 2 * np.pi * fr
        gamma = s12 / np.sqrt(s11 * s22)
        rows = []
        edges = np.array([0.1, 0.3, 1.0, 2.0, 4.0, 8.0, 16.0]) / b
        for lo, hi in zip(edges[:-1], edges[1:]):
            sel = (om >= lo) & (om < hi) & (om > kmin)
            # band-limited theory = x K1(x) to < 1e-4 for omega > omega_min (docs/surface-2d.md)
            rows.append({"omega_B": [float(lo * b), float(hi * b)], "bins": int(sel.sum()),
                         "gamma_estimated": float(gamma[sel].mean()),
                         "gamma_theory": float(track_coherence(om[sel], b).mean()),
                         "gamma_method_expected": float(field.expected_track_coherence(om[sel], b).mean())})
        coh[f"B_{b}_m"] = rows
    res["coherence"] = coh

    om = np.geomspace(2 * kmin, kmax / 2, 400)
    err = field.expected_cut_psd(om) / phi_band(om, kmin, kmax, phi0) - 1
    res["method_expected_psd_error"] = [
        {"omega_rad_m": [lo, hi], "max_abs": float(np.abs(err[(om >= lo) & (om < hi)]).max()),
         "mean": float(err[(om >= lo) & (om < hi)].mean())}
        for lo, hi in [(2 * kmin, 1.0), (1.0, 10.0), (10.0, 100.0), (100.0, kmax / 2)]
    ]
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=4, help="passes of 300 m (default 4)")
    ap.add_argument("--window", type=float, default=20.0, help="window / baseline side, m")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--accuracy", action="store_true", help="Monte-Carlo PSD/coherence errors instead")
    args = ap.parse_args()
    if args.accuracy:
        t = time.perf_counter()
        res = accuracy(args.seed)
        res["seconds"] = time.perf_counter() - t
        print(json.dumps(res, indent=2))
        return

    side, ds, speed = 300.0, 0.01, 10.0
    out: dict[str, object] = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": __import__("os").cpu_count(),
    }
    tracemalloc.start()

    # ---- lazy field ------------------------------------------------------------------------
    t0 = time.perf_counter()
    field = SurfaceField(1e-6, seed=args.seed)
    field.height(0.0, 0.0)  # plan + numba kernel (cached compile)
    out["lazy_setup_s"] = time.perf_counter() - t0
    out["lazy_layers"] = len(field.layers())
    out["lazy_band_rad_m"] = [field.omega_min, field.omega_max]

    x, y, psi = serpentine(args.lines, side, 70.0, ds)
    t = np.arange(x.size) * ds / speed
    n_points = x.size * WHEELS.shape[0]
    chunk = 20000  # samples of the pose per call, as a simulation loop would ask
    t1 = time.perf_counter()
    for a in range(0, x.size, chunk):
        b = min(x.size, a + chunk + 1)
        wheel_track_heights(field, t[a:b], x[a:b], y[a:b], psi[a:b], WHEELS)
    cold = time.perf_counter() - t1
    info_cold = field.cache_info()
    # second pass over the last 60 m (tiles still cached)
    m = int(60.0 / ds)
    t2 = time.perf_counter()
    reps = 5
    for _ in range(reps):
        wheel_track_heights(field, t[-m:], x[-m:], y[-m:], psi[-m:], WHEELS)
    warm = (time.perf_counter() - t2) / reps
    out["tracks"] = {
        "area_m": [side, side],
        "path_length_m": float(x.size * ds),
        "sample_spacing_m": ds,
        "wheels": int(WHEELS.shape[0]),
        "points": int(n_points),
        "seconds_first_pass": cold,
        "points_per_s_first_pass": n_points / cold,
        "points_per_s_cached": m * WHEELS.shape[0] / warm,
        "real_time_factor_first_pass_at_10_m_s_1_kHz": (x.size * ds / speed) / cold,
        "tiles_generated": info_cold["misses"],
        "tile_cache": {
            "tiles_held": info_cold["tiles"],
            "bytes": info_cold["bytes"],
            "capacity_tiles": info_cold["capacity_tiles"],
        },
    }
    _, peak_lazy = tracemalloc.get_traced_memory()
    out["tracks"]["peak_traced_bytes"] = peak_lazy

    # ---- windows: lazy field vs single FFT --------------------------------------------------
    w = args.window
    n_side = int(round(w / ds))
    grid = np.arange(n_side) * ds
    tracemalloc.reset_peak()
    base_traced0, _ = tracemalloc.get_traced_memory()
    t3 = time.perf_counter()
    zw = field.window(grid + 5000.0, grid + 5000.0)  # fresh ground: tiles generated
    t_window = time.perf_counter() - t3
    _, peak_w = tracemalloc.get_traced_memory()
    del zw
    field.clear_cache()

    tracemalloc.reset_peak()
    base_traced1, _ = tracemalloc.get_traced_memory()
    t4 = time.perf_counter()
    xb, yb, zb = generate_surface_fft(w, w, ds, 1e-6, seed=args.seed)
    t_fft = time.perf_counter() - t4
    _, peak_fft = tracemalloc.get_traced_memory()
    nb = zb.size
    del xb, yb, zb
    fft_bytes = peak_fft - base_traced1
    out["window"] = {
        "size_m": [w, w],
        "spacing_m": ds,
        "points": int(n_side * n_side),
        "lazy_seconds": t_window,
        "lazy_points_per_s": n_side * n_side / t_window,
        "lazy_peak_traced_bytes_above_base": int(peak_w - base_traced0),
        "fft_seconds": t_fft,
        "fft_points_per_s": nb / t_fft,
        "fft_peak_traced_bytes": int(fft_bytes),
        "fft_bytes_per_point": fft_bytes / nb,
        "ratio_lazy_time_over_fft_time": t_window / t_fft,
    }
    n_big = (side / ds) ** 2
    out["fft_baseline_300m_at_1cm"] = {
        "grid_points": n_big,
        "estimated_bytes": fft_bytes / nb * n_big,
        "estimated_GiB": fft_bytes / nb * n_big / 2**30,
        "note": "peak traced bytes per point of the 20 m run times the 300 m grid's points",
    }
    tracemalloc.stop()
    out["ratio_fft_300m_bytes_over_lazy_track_peak_bytes"] = fft_bytes / nb * n_big / peak_lazy
    out["max_rss_bytes"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out["total_seconds"] = time.perf_counter() - t0
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
