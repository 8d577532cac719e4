"""1-D profile generation, PSD estimation/classification and profile files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, signal

from wmds import InputFileError, ParameterError
from wmds.surface import (
    analyze_profile,
    class_roughness,
    generate_profile,
    read_profile,
    roughness_psd,
    write_profile,
)

# ---------------------------------------------------------------------------------------------
# generation


def _harmonic_sum(n, dx, phi0, w, lo=None, hi=None, alpha=None):
    """Independent evaluation of sum_k Phi(Omega_k) dOmega over the harmonics in [lo, hi]."""
    d_om = 2 * math.pi / (n * dx)
    om = np.arange(1, n // 2 + 1) * d_om
    lo = d_om if lo is None else lo
    hi = math.pi / dx if hi is None else hi
    om = om[(om >= lo * (1 - 1e-9)) & (om <= hi * (1 + 1e-9))]
    return float(np.sum(roughness_psd(om, phi0, w, plateau_alpha=alpha)) * d_om), om, d_om


@pytest.mark.parametrize("n", [4096, 4097])
@pytest.mark.parametrize("w", [2.0, 2.6])
def test_parseval_deterministic_amplitudes_exact(n, w):
    dx = 0.05
    x, z = generate_profile(n * dx, dx, 3e-6, w, seed=7)
    assert x.size == n and x[1] - x[0] == pytest.approx(dx)
    expected, _, _ = _harmonic_sum(n, dx, 3e-6, w)
    assert abs(z.mean()) < 1e-12 * math.sqrt(expected)
    assert np.mean(z**2) == pytest.approx(expected, rel=1e-10)


def test_parseval_plateau_and_band_limits_exact():
    n, dx = 8000, 0.02
    x, z = generate_profile(n * dx, dx, 1e-6, seed=3, plateau_alpha=0.5, omega_min=0.3, omega_max=40.0)
    expected, om, d_om = _harmonic_sum(n, dx, 1e-6, 2.0, 0.3, 40.0, alpha=0.5)
    assert np.mean(z**2) == pytest.approx(expected, rel=1e-10)
    # no energy outside the band, the exact amplitude sqrt(2 Phi dOmega) inside
    spec = np.fft.rfft(z) * 2 / n
    k = np.arange(spec.size)
    inside = np.isin(k, np.round(om / d_om).astype(int))
    assert np.max(np.abs(spec[~inside])) < 1e-12 * np.max(np.abs(spec))
    amp = np.sqrt(2 * roughness_psd(k[inside] * d_om, 1e-6, plateau_alpha=0.5) * d_om)
    assert np.allclose(np.abs(spec[inside]), amp, rtol=1e-9)


def test_variance_approaches_the_integral_of_the_psd():
    # sum_k Phi(Omega_k) dOmega is the midpoint rule of int Phi dOmega over
    # [Omega_first - dOmega/2, Omega_last + dOmega/2]; its relative error is about
    # w (w + 1) / 24 (dOmega / Omega_min)^2 = 1e-4 for Omega_min = 50 dOmega.
    n, dx = 20000, 0.01
    d_om = 2 * math.pi / (n * dx)
    lo = 50 * d_om
    _, z = generate_profile(n * dx, dx, 2e-6, seed=11, omega_min=lo)
    _, om, _ = _harmonic_sum(n, dx, 2e-6, 2.0, lo)
    var_int, _ = integrate.quad(lambda o: roughness_psd(o, 2e-6), om[0] - d_om / 2, om[-1] + d_om / 2, epsabs=0)
    assert np.var(z) == pytest.approx(var_int, rel=1e-3)


def test_rayleigh_amplitudes_have_the_same_mean_square():
    # A_k^2 is exponential with mean 2 Phi dOmega, so the variance of one profile is a sum of
    # independent exponentials: relative standard deviation sqrt(sum p_k^2) / sum p_k.
    n, dx = 4000, 0.05
    d_om = 2 * math.pi / (n * dx)
    lo = 20 * d_om
    expected, om, _ = _harmonic_sum(n, dx, 1e-6, 2.0, lo)
    p = roughness_psd(om, 1e-6) * d_om
    rel_sd = math.sqrt(np.sum(p**2)) / np.sum(p)
    variances = [np.var(generate_profile(n * dx, dx, 1e-6, seed=s, omega_min=lo, rayleigh=True)[1]) for s in range(40)]
    assert np.mean(variances) == pytest.approx(expected, abs=4 * rel_sd / math.sqrt(40) * expected)
    assert np.std(variances) == pytest.approx(rel_sd * expected, rel=0.5)  # chi-square spread of 40 draws


def test_seed_reproducible():
    a = generate_profile(100.0, 0.1, 1e-6, seed=5)[1]
    b = generate_profile(100.0, 0.1, 1e-6, seed=np.random.default_rng(5))[1]
    c = generate_profile(100.0, 0.1, 1e-6, seed=6)[1]
    assert a.size == 1000
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"omega_max": 100.0}, "Nyquist"),
        ({"omega_min": 5.0, "omega_max": 1.0}, "must not exceed"),
        ({"omega_min": -1.0}, "> 0"),
        ({"plateau_alpha": 0.01, "waviness": 2.5}, "waviness 2"),
    ],
)
def test_generation_rejects_bad_band(kwargs, fragment):
    w = kwargs.pop("waviness", 2.0)
    with pytest.raises(ParameterError) as info:
        generate_profile(100.0, 0.1, 1e-6, w, seed=1, **kwargs)
    assert fragment in str(info.value)


def test_generation_rejects_bad_sizes():
    with pytest.raises(ParameterError):
        generate_profile(0.2, 0.1, 1e-6, seed=1)
    with pytest.raises(ParameterError):
        generate_profile(10.0, -0.1, 1e-6, seed=1)
    with pytest.raises(ParameterError):
        generate_profile(10.0, 0.1, -1e-6, seed=1)


# ---------------------------------------------------------------------------------------------
# estimation


def _theoretical_spread(fit: dict, dx: float) -> tuple[float, float]:
    """Standard deviations of ln Phi0 and w expected from the Welch statistics.

    Each Welch bin is a chi-square estimate with nu = 2K / (1 + 2 (1 - 1/K) rho) degrees of
    freedom (K Hann segments at 50 % overlap, rho the squared overlap correlation of the window,
    Welch 1967), relative variance 2 / nu. Neighbouring Hann bins are correlated (power
    correlation (2/3)^2 and (1/6)^2 at lags 1 and 2), which inflates the variance of a sum over
    bins by 1 + 2 (4/9 + 1/36). The fit weights bins by 1/n.
    """
    seg = fit["segment_length_m"]
    nseg = int(round(seg / dx))
    k = fit["n_segments"]
    win = signal.get_window("hann", nseg)
    rho = (np.sum(win[nseg // 2 :] * win[: nseg - nseg // 2]) / np.sum(win**2)) ** 2
    nu = 2 * k / (1 + 2 * (1 - 1 / k) * rho)
    n_lo, n_hi = fit["band_cycles_per_m"]
    f = np.arange(round(n_lo * seg), round(n_hi * seg) + 1) / seg
    wts = 1 / f
    xs = np.log(2 * math.pi * f)
    infl = 1 + 2 * (4 / 9 + 1 / 36)
    xbar = np.sum(wts * xs) / np.sum(wts)
    var_level = 2 / nu * infl * np.sum(wts**2) / np.sum(wts) ** 2
    var_w = 2 / nu * infl * np.sum(wts**2 * (xs - xbar) ** 2) / np.sum(wts * (xs - xbar) ** 2) ** 2
    return math.sqrt(var_level + xbar**2 * var_w), math.sqrt(var_w)


@pytest.mark.parametrize(("w", "rayleigh", "seed"), [(2.0, True, 1), (2.0, False, 2), (2.5, True, 3), (1.7, True, 4)])
def test_psd_level_and_slope_recovered(w, rayleigh, seed):
    dx, phi0 = 0.02, class_roughness("B")
    x, z = generate_profile(2000.0, dx, phi0, w, seed=seed, rayleigh=rayleigh)
    res = analyze_profile(x, z)
    # documented design: segments reaching 0.011 cycles/m at bin 5 (455 m), 7 of them at 50 %
    assert res.fit["segment_length_m"] == pytest.approx(5 / 0.011, abs=dx)
    assert res.fit["n_segments"] == 7
    assert res.fit["window"] == "hann"
    sd_level, sd_w = _theoretical_spread(res.fit, dx)
    assert 0.01 < sd_level < 0.1  # sanity of the spread itself (a few per cent)
    assert math.log(res.roughness_coefficient_m3 / phi0) == pytest.approx(0.0, abs=4 * sd_level)
    assert res.waviness == pytest.approx(w, abs=4 * sd_w)
    assert res.fit["r_squared"] > 0.8


def test_band_rms_and_class_of_a_generated_profile():
    dx = 0.02
    phi0 = class_roughness("C")
    x, z = generate_profile(2000.0, dx, phi0, seed=8, rayleigh=True)
    res = analyze_profile(x, z)
    assert res.iso8608_class == "C"  # the mean is a factor 2 from both limits, far beyond the spread
    lo, hi = res.fit["band_rad_per_m"]
    band_var, _ = integrate.quad(lambda o: roughness_psd(o, phi0), lo, hi, epsabs=0)
    # the band r.m.s. is dominated by the lowest decade (few Welch bins): allow 20 % in variance
    assert res.band_rms_m**2 == pytest.approx(band_var, rel=0.2)
    d = res.to_dict()
    assert set(d) == {"roughness_coefficient_m3", "waviness", "iso8608_class", "rms_m", "band_rms_m", "fit"}
    import json

    json.dumps(d)
    assert res.omega.shape == res.phi.shape and np.all(res.omega > 0)


def test_rms_is_of_the_detrended_profile():
    dx = 0.05
    x, z = generate_profile(1000.0, dx, 1e-6, seed=9)
    tilted = z + 0.3 + 0.01 * x
    res = analyze_profile(x, tilted)
    resid = z - np.polyval(np.polyfit(x, z, 1), x)
    assert res.rms_m == pytest.approx(np.sqrt(np.mean(resid**2)), rel=1e-9)
    # the trend changes neither level nor slope (linear detrend in every Welch segment)
    ref = analyze_profile(x, z)
    assert res.roughness_coefficient_m3 == pytest.approx(ref.roughness_coefficient_m3, rel=1e-6)


def test_gaps_split_into_segments():
    dx = 0.02
    phi0 = class_roughness("B")
    x, z = generate_profile(2400.0, dx, phi0, seed=10, rayleigh=True)
    z = z.copy()
    z[50000:50500] = np.nan  # 10-m gap
    z[90000:90010] = np.nan
    z[119000:] = np.nan  # a short tail fragment and a NaN end
    res = analyze_profile(x, z)
    assert res.fit["stretches_used"] >= 2
    assert res.fit["samples_used_fraction"] < 1.0
    sd_level, sd_w = _theoretical_spread(res.fit, dx)
    assert math.log(res.roughness_coefficient_m3 / phi0) == pytest.approx(0.0, abs=4 * sd_level)
    assert res.waviness == pytest.approx(2.0, abs=4 * sd_w)


def test_fixed_waviness():
    x, z = generate_profile(1000.0, 0.02, 1e-6, 2.0, seed=12)
    res = analyze_profile(x, z, fixed_waviness=2.0)
    assert res.waviness == 2.0 and res.fit["waviness_fixed"]
    assert res.roughness_coefficient_m3 == pytest.approx(1e-6, rel=0.25)


def test_rejects_too_short_and_too_coarse_records():
    x, z = generate_profile(10.0, 0.05, 1e-6, seed=1)
    with pytest.raises(ParameterError, match="too short.*at least .* m"):
        analyze_profile(x, z)
    x, z = generate_profile(20000.0, 20.0, 1e-6, seed=1)
    with pytest.raises(ParameterError, match="too coarse.*at most .* m"):
        analyze_profile(x, z)
    # the needed length the message names is indeed enough
    x, z = generate_profile(15.0, 0.05, 1e-6, seed=1)
    analyze_profile(x, z)


def test_rejects_non_uniform_x_and_bad_arguments():
    x = np.arange(5000) * 0.1
    z = np.zeros_like(x)
    x[100] += 0.05
    with pytest.raises(InputFileError, match="not uniform"):
        analyze_profile(x, z)
    with pytest.raises(ParameterError):
        analyze_profile(np.arange(10.0), np.zeros(9))
    with pytest.raises(ParameterError):
        analyze_profile(np.arange(5000) * 0.1, np.zeros(5000), band_cycles_per_m=(1.0, 0.5))


# ---------------------------------------------------------------------------------------------
# files


def test_write_read_round_trip_csv_and_parquet(tmp_path):
    x, z = generate_profile(50.0, 0.05, 1e-6, seed=2)
    z = z.copy()
    z[10:20] = np.nan
    for name in ("p.csv", "p.parquet"):
        path = write_profile(tmp_path / name, x, z)
        x2, z2 = read_profile(path)
        assert np.array_equal(x2, x)
        assert np.array_equal(np.isnan(z2), np.isnan(z))
        assert np.array_equal(z2[~np.isnan(z)], z[~np.isnan(z)])
    assert not list(tmp_path.glob(".*part*"))  # no temporary files left


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.one_of(st.floats(min_value=-1e3, max_value=1e3), st.just(float("nan"))), min_size=2, max_size=40
    ),
    st.floats(min_value=1e-4, max_value=10.0),
)
def test_round_trip_any_heights(tmp_path_factory, heights, dx):
    path = tmp_path_factory.mktemp("h") / "p.csv"
    z = np.array(heights)
    x = np.arange(z.size) * dx
    write_profile(path, x, z)
    x2, z2 = read_profile(path)
    assert np.array_equal(x2, x)
    assert np.array_equal(np.nan_to_num(z2, nan=1e300), np.nan_to_num(z, nan=1e300))


def test_read_accepts_gaps(tmp_path):
    path = tmp_path / "gaps.csv"
    path.write_text("x_m,z_m\n0.0,0.001\n0.1,\n0.2,nan\n0.3,0.002\n")
    x, z = read_profile(path)
    assert np.isnan(z[1]) and np.isnan(z[2]) and z[3] == 0.002


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("x_m,z_m\n0.0,0.1\n0.1,0.2,0.3\n0.2,0.1\n", "comma-separated"),
        ("x_m,h_m\n0.0,0.1\n0.1,0.2\n", "missing column(s) z_m"),
        ("x_m,z_m\n0.0,0.1\n0.1,0.2\n0.25,0.1\n0.3,0.0\n", "not uniform"),
        ("x_m,z_m\n0.0,0.1\n0.0,0.2\n", "increase"),
        ("x_m,z_m\n0.0,0.1\n,0.2\n0.2,0.1\n", "x_m"),
        ("x_m,z_m\n0.0,0.1\n0.1,inf\n", "infinite"),
        ("x_m,z_m\n0.0,0.1\n0.1,abc\n", "non-numeric"),
    ],
)
def test_read_rejects_bad_files(tmp_path, text, fragment):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputFileError) as info:
        read_profile(path)
    assert fragment in str(info.value)


def test_write_rejects_mismatched_arrays(tmp_path):
    with pytest.raises(ParameterError):
        write_profile(tmp_path / "p.csv", np.arange(3.0), np.zeros(4))
