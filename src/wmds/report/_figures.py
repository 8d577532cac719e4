"""Figures of the report (matplotlib, Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from wmds import perception, surface  # noqa: E402

_CLASS_LETTERS = "ABCDEFGH"


def _log_bins(x: np.ndarray, y: np.ndarray, per_decade: int = 10) -> tuple[np.ndarray, np.ndarray]:
    """Averages of y in logarithmic bands of x (geometric band centres), empty bands dropped."""
    lo, hi = np.floor(np.log10(x.min()) * per_decade), np.ceil(np.log10(x.max()) * per_decade)
    edges = 10.0 ** (np.arange(lo, hi + 1) / per_decade)
    idx = np.digitize(x, edges)
    bands = np.unique(idx)
    xc = np.sqrt(edges[bands - 1] * edges[bands])
    yc = np.array([y[idx == i].mean() for i in bands])
    return xc, yc


def floor_psd(ov, *, asphalt_phi_m3: float | None = None):
    """Estimated displacement PSD of the floor's cuts against the ISO 8608 classes."""
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    omega = ov.omega_radpm
    keep = omega > 0
    om = np.geomspace(max(omega[keep].min(), 1e-3), omega.max(), 200)
    for letter in "ABCDE":
        upper = surface.class_roughness(letter, "upper", waviness=2.0)
        ax.loglog(om, surface.roughness_psd(om, upper, 2.0), color="0.6", lw=0.8, ls="--")
        ax.text(om[-1] * 1.05, surface.roughness_psd(om[-1], upper, 2.0), f"{letter}/{chr(ord(letter) + 1)}",
                fontsize=7, color="0.4", va="center")
    ax.loglog(omega[keep], ov.phi_estimated_m3[keep], color="C0", lw=0.5, alpha=0.35)
    ob, pb = _log_bins(omega[keep], ov.phi_estimated_m3[keep], per_decade=10)
    ax.loglog(ob, pb, "o-", color="C0", ms=3, lw=1.2,
              label=f"estimated, mean of {len(ov.cut_roughness_m3)} cuts (tenth-decade bands)")
    ax.loglog(om, surface.roughness_psd(om, ov.roughness_coefficient_m3, ov.waviness), color="C3", lw=1.5,
              label=f"specified: {ov.roughness_coefficient_m3 * 1e6:.3g} cm^3, w = {ov.waviness:g}")
    if asphalt_phi_m3:
        ax.loglog(om, surface.roughness_psd(om, asphalt_phi_m3, 2.0), color="C2", lw=1.0, ls=":",
                  label=f"2 mm depth gauge (best asphalt): {asphalt_phi_m3 * 1e6:.3g} cm^3")
    ax.set_xlabel("spatial circular frequency Omega, rad/m")
    ax.set_ylabel("displacement PSD Phi_h, m^3")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    return fig


def floor_map(ov):
    """Heights of a small window of the floor."""
    fig, ax = plt.subplots(figsize=(5.6, 4.6))
    mesh = ax.pcolormesh(ov.window_x_m, ov.window_y_m, ov.window_z_m * 1e3, shading="auto", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="height, mm")
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    return fig


def depth_gauge_histogram(windows_m: np.ndarray, predicted_mean_m: float, length_m: float):
    """Distribution of the window depth gauges along the cuts."""
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    ax.hist(windows_m * 1e3, bins=60, color="C0", alpha=0.8, density=True)
    ax.axvline(np.mean(windows_m) * 1e3, color="k", lw=1.2, label=f"mean {np.mean(windows_m) * 1e3:.2f} mm")
    ax.axvline(predicted_mean_m * 1e3, color="C3", lw=1.2, ls="--",
               label=f"relation {predicted_mean_m * 1e3:.2f} mm")
    ax.set_xlabel(f"depth gauge over {length_m:g} m (chord), mm")
    ax.set_ylabel("density, 1/mm")
    ax.legend(fontsize=8)
    return fig


def depth_gauge_relation(rel, *, floor_phi_m3: float | None = None, asphalt_depth_m: float = 2e-3):
    """Mean depth gauge against roughness coefficient, with classes and the asphalt target."""
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    phi = np.geomspace(1e-8, 1e-3, 200)
    ax.loglog(phi * 1e6, rel.depth_gauge(phi) * 1e3, color="C0",
              label=f"d = {rel.coefficient:.4g} Phi^{rel.exponent:.3g}")
    lo, hi = rel.coefficient_ci95
    ax.fill_between(phi * 1e6, lo * phi ** rel.exponent * 1e3, hi * phi ** rel.exponent * 1e3,
                    color="C0", alpha=0.25, label="95 % confidence")
    for letter in "ABCDE":
        upper = surface.class_roughness(letter, "upper", waviness=2.0)
        ax.axvline(upper * 1e6, color="0.7", lw=0.8, ls="--")
        mean = surface.class_roughness(letter, "mean", waviness=2.0)
        ax.text(mean * 1e6, rel.depth_gauge(1e-8) * 1e3 * 1.3, letter,
                ha="center", fontsize=9, color="0.35")
    ax.axhline(asphalt_depth_m * 1e3, color="C2", ls=":", label="asphalt at best (2 mm)")
    if floor_phi_m3:
        ax.plot([floor_phi_m3 * 1e6], [rel.depth_gauge(floor_phi_m3) * 1e3], "o", color="C3",
                label="default floor")
    ax.set_xlabel("roughness coefficient Phi_h(1 rad/m), cm^3")
    ax.set_ylabel(f"mean depth gauge over {rel.length_m:g} m, mm")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return fig


def weightings():
    """|W(f)| of the ISO 2631-1 frequency weightings."""
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    f = np.geomspace(0.01, 400.0, 600)
    for name in perception.WEIGHTINGS:
        ax.loglog(f, perception.weighting_factor(name, f), label=name)
    ax.set_ylim(1e-3, 2.0)
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel("|W(f)|")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=3)
    return fig


def horizontal_overview(run):
    """Trajectory, demanded vs perceived specific force, speed and distance from the origin."""
    p = run.platform
    ch, t = p.channels, p.t_s
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    ax = axes[0, 0]
    ax.plot(ch["x_m"], ch["y_m"], lw=1.0, label="platform")
    ax.plot(run.mca["x_m"], run.mca["y_m"], lw=0.8, ls="--", color="0.5", label="MCA reference")
    ax.plot([0], [0], "k+", ms=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (earth), m")
    ax.set_ylabel("y (earth), m")
    ax.legend(fontsize=8)
    for k, (axis, label) in enumerate((("x", "longitudinal"), ("y", "lateral"))):
        ax = axes[0, 1] if k == 0 else axes[1, 0]
        ax.plot(t, getattr(run, f"demand_{axis}_mps2"), lw=1.0, label="scaled demand s a^V")
        ax.plot(t, getattr(run, f"perceived_{axis}_mps2"), lw=0.7, alpha=0.8, label="perceived at the head")
        ax.set_xlabel("t, s")
        ax.set_ylabel(f"{label} specific force, m/s^2")
        ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(t, np.hypot(ch["v_x_mps"], ch["v_y_mps"]), lw=1.0, label="speed, m/s")
    ax2 = ax.twinx()
    ax2.plot(t, np.hypot(ch["x_m"], ch["y_m"]), lw=1.0, color="C3", label="distance from origin, m")
    ax.set_xlabel("t, s")
    ax.set_ylabel("speed, m/s")
    ax2.set_ylabel("distance from origin, m", color="C3")
    fig.tight_layout()
    return fig


def wheel_units(run):
    """Friction utilisation and steering angle of each wheel unit."""
    p = run.platform
    ch, t = p.channels, p.t_s
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for i in (1, 2, 3):
        axes[0].plot(t, ch[f"mu_use{i}"], lw=0.8, label=f"wheel {i}")
        axes[1].plot(t, np.degrees(ch[f"delta{i}_rad"]), lw=0.8, label=f"wheel {i}")
    axes[0].axhline(1.0, color="k", lw=0.8, ls=":")
    axes[0].set_ylabel("friction utilisation |F| / (mu Fz)")
    axes[1].set_ylabel("steering angle, deg (unwrapped)")
    axes[1].set_xlabel("t, s")
    axes[0].legend(fontsize=8, ncol=3)
    fig.tight_layout()
    return fig


def acceptable_roughness_vs_scale(grid):
    """Acceptable roughness coefficient against the scaling factor, one curve per exceedance
    (median over seeds, the band their range), with the ISO 8608 class limits and asphalt.
    ``grid``: a :class:`wmds.studies.AcceptableSurfaceGrid`."""
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    rows = grid.rows
    for k, e in enumerate(grid.exceedances):
        sel = [r for r in rows if r.exceedance == e]
        s = np.array([r.scale for r in sel])
        med = np.array([r.roughness_coefficient_m3 for r in sel]) * 1e6
        lo = np.array([r.roughness_coefficient_m3_range[0] for r in sel]) * 1e6
        hi = np.array([r.roughness_coefficient_m3_range[1] for r in sel]) * 1e6
        ax.semilogy(s, med, "o-", color=f"C{k}", label=f"exceedance {e:.0%}")
        ax.fill_between(s, lo, hi, color=f"C{k}", alpha=0.2, lw=0)
    ax.axhline(grid.asphalt_roughness_coefficient_m3 * 1e6, color="0.3", ls="--", lw=1,
               label="asphalt (2 mm depth gauge)")
    ax.axhline(surface.class_roughness("A", "upper", waviness=grid.waviness) * 1e6, color="0.6", ls=":", lw=1,
               label="ISO 8608 class A/B limit")
    ax.set_xlabel("motion scaling factor s")
    ax.set_ylabel("acceptable roughness coefficient, cm³")
    ax.set_title(f"{grid.design}: acceptable floor ({grid.tyre} tyre)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def vertical_overview(t_s: np.ndarray, a_v: np.ndarray, threshold: float, psd: dict):
    """Running total vibration value at the head against the threshold; weighted PSDs."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.2))
    ax1.plot(t_s, a_v, lw=0.6, color="C0", label="a_v (1 s running, z + pitch + roll)")
    ax1.axhline(threshold, color="C3", ls="--", lw=1, label=f"perception threshold {threshold:g} m/s²")
    ax1.set_xlabel("time, s")
    ax1.set_ylabel("a_v, m/s²")
    ax1.set_yscale("log")
    ax1.set_ylim(threshold / 100.0, max(float(np.max(a_v)), threshold) * 2.0)
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8, loc="lower right")
    top = 0.0
    for (name, (f, p)), c in zip(psd.items(), ("C0", "C1", "C2")):
        keep = f > 0
        ax2.loglog(f[keep], p[keep], color=c, lw=0.8, label=name)
        top = max(top, float(np.max(p[keep])))
    if top > 0:
        ax2.set_ylim(top * 1e-7, top * 3.0)
    ax2.set_xlabel("frequency, Hz")
    ax2.set_ylabel("weighted PSD, (m/s²)²/Hz; pitch, roll (rad/s²)²/Hz")
    ax2.set_xlim(0.5, 100)
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def acceptable_floor_bars(by_exceedance, asphalt_phi_m3: float, floor_phi_m3: float):
    """Acceptable roughness per allowed exceedance (a sequence of
    :class:`wmds.studies.ExceedanceSummary`) beside asphalt and the report's default floor."""
    fig, ax = plt.subplots(figsize=(7.0, 3.6))
    labels = [f"acceptable,\n{r.exceedance:.0%} above" for r in by_exceedance] + ["default floor", "asphalt\n(2 mm)"]
    values = [r.roughness_coefficient_m3 for r in by_exceedance] + [floor_phi_m3, asphalt_phi_m3]
    lo = [r.roughness_coefficient_m3 - r.roughness_coefficient_m3_range[0] for r in by_exceedance] + [0, 0]
    hi = [r.roughness_coefficient_m3_range[1] - r.roughness_coefficient_m3 for r in by_exceedance] + [0, 0]
    colors = ["C0"] * len(by_exceedance) + ["0.5", "0.3"]
    x = np.arange(len(values))
    ax.bar(x, np.array(values) * 1e6, color=colors, yerr=np.array([lo, hi]) * 1e6, capsize=3)
    ax.set_yscale("log")
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("roughness coefficient, cm³")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# hexapod control (06-hexapod.md)
# --------------------------------------------------------------------------------------------


def hexapod_bode(control_design, dofs=("heave", "pitch"), f_hz: np.ndarray | None = None):
    """Bode plots of the disturbance behaviour DB, the manipulation reaction MRB and the CLC open
    loop ``G_0 = G_C G_act G_DT MRB`` per DoF (``control_design``: a
    :class:`wmds.hexapod.ControlDesign`), 0.1-100 Hz."""
    f = np.logspace(-1.0, 2.0, 1200) if f_hz is None else np.asarray(f_hz, float)
    s = 2j * np.pi * f
    act = control_design.actuator
    fig, axes = plt.subplots(2, len(dofs), figsize=(4.2 * len(dofs), 6.0), sharex=True, squeeze=False)
    for k, dof in enumerate(dofs):
        plant, ctrl = control_design.plant.dof(dof), control_design.controllers[dof]
        curves = {"DB (hexapod locked)": plant.db_response(s), "MRB": plant.mrb_response(s),
                  "G_0 (CLC open loop)": ctrl.response(s) * act.response(s) * plant.mrb_response(s)}
        for (name, h), c in zip(curves.items(), ("C0", "C1", "C3")):
            axes[0, k].semilogx(f, 20.0 * np.log10(np.abs(h)), color=c, lw=1.0, label=name)
            axes[1, k].semilogx(f, np.degrees(np.unwrap(np.angle(h))), color=c, lw=1.0)
        axes[0, k].axhline(0.0, color="0.5", lw=0.6)
        axes[1, k].axhline(-180.0, color="0.5", lw=0.6, ls="--")
        axes[0, k].set_title(dof)
        axes[0, k].set_ylabel("magnitude, dB")
        axes[1, k].set_ylabel("phase, deg")
        axes[1, k].set_xlabel("frequency, Hz")
        for ax in axes[:, k]:
            ax.grid(True, which="both", alpha=0.3)
            ax.set_xlim(f[0], f[-1])
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def _db_array(values) -> np.ndarray:
    """A (nested) list of dB values with None (unstable) as a masked array."""
    a = np.array([[np.nan if v is None else float(v) for v in row] for row in values], float)
    return np.ma.masked_invalid(a)


def hexapod_robustness(rob, dof: str = "heave"):
    """Relative attenuation (dB) of the fixed CLC design of ``dof`` over natural-frequency and
    damping factors of the plant (unstable cells hatched), and against the dead time for every
    DoF (``rob``: a :class:`wmds.hexapod.Robustness`)."""
    import matplotlib.colors as mcolors

    ff, df = np.asarray(rob.frequency_factors, float), np.asarray(rob.damping_factors, float)
    grid = _db_array(getattr(rob, dof).attenuation_db)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.4), gridspec_kw={"width_ratios": [1.25, 1.0]})

    def edges(x: np.ndarray) -> np.ndarray:
        if x.size == 1:
            return np.array([x[0] * 0.95, x[0] * 1.05])
        mid = 0.5 * (x[1:] + x[:-1])
        return np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])

    fe, de = edges(ff), edges(df)
    ax1.add_patch(plt.Rectangle((fe[0], de[0]), fe[-1] - fe[0], de[-1] - de[0], facecolor="0.85",
                                hatch="xx", edgecolor="0.55", lw=0, label="unstable"))
    lim = float(np.max(np.abs(grid))) if grid.count() else 1.0
    norm = mcolors.TwoSlopeNorm(vcenter=0.0, vmin=-max(lim, 1e-3), vmax=max(lim, 1e-3))
    mesh = ax1.pcolormesh(fe, de, grid, cmap="RdBu_r", norm=norm, shading="flat")
    fig.colorbar(mesh, ax=ax1, label="20 log10 Λ, dB (< 0: control attenuates)")
    ax1.plot([1.0], [1.0], marker="+", color="k", ms=12, mew=1.5, ls="", label="nominal plant")
    ax1.set_xlim(fe[0], fe[-1])
    ax1.set_ylim(de[0], de[-1])
    ax1.set_xlabel("natural-frequency factor")
    ax1.set_ylabel("damping-ratio factor")
    ax1.set_title(f"{dof}: {rob.variant} design, dead time {rob.dead_time_s * 1e3:g} ms")
    ax1.legend(fontsize=8, loc="upper right")
    t_ms = np.asarray(rob.dead_times_s, float) * 1e3
    for k, name in enumerate(("heave", "pitch", "roll")):
        d = getattr(rob, name)
        y = np.array([np.nan if v is None else float(v) for v in d.dead_time_attenuation_db])
        ax2.plot(t_ms, y, "o-", color=f"C{k}", ms=3, lw=1.0,
                 label=f"{name} (break-even {d.dead_time_break_even_s * 1e3:g} ms)")
    ax2.axhline(0.0, color="0.3", lw=0.8)
    ax2.axvline(rob.dead_time_s * 1e3, color="0.5", ls="--", lw=0.8, label="design dead time")
    ax2.set_xlabel("dead time, ms")
    ax2.set_ylabel("20 log10 Λ, dB (gaps: unstable)")
    ax2.set_title("nominal plant against the dead time")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def hexapod_requirements(req):
    """Largest leg stroke, velocity and acceleration against the floor's roughness, each with its
    limit (``req``: a :class:`wmds.studies.HexapodRequirements`)."""
    phi = np.array([r.roughness_coefficient_m3 for r in req.rows]) * 1e6
    ok = np.array([r.within_limits for r in req.rows], bool)
    panels = (("stroke from mid-stroke, m", [r.stroke_m for r in req.rows], req.stroke_limit_m),
              ("leg velocity, m/s", [r.velocity_mps for r in req.rows], req.velocity_limit_mps),
              ("leg acceleration, m/s²", [r.acceleration_mps2 for r in req.rows], req.acceleration_limit_mps2))
    fig, axes = plt.subplots(1, 3, figsize=(12.0, 3.8))
    for ax, (label, values, limit) in zip(axes, panels):
        v = np.asarray(values, float)
        ax.loglog(phi, v, "-", color="C0", lw=1.0)
        ax.loglog(phi[ok], v[ok], "o", color="C0", ms=4, label="all legs within limits")
        if np.any(~ok):
            ax.loglog(phi[~ok], v[~ok], "x", color="C3", ms=6, mew=1.5, label="a limit exceeded")
        ax.axhline(limit, color="C3", ls="--", lw=1.0, label=f"limit {limit:g}")
        ax.set_xlabel("roughness coefficient, cm³")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{req.design}: hexapod use with {req.control} ({req.minutes:g} min drive, s = {req.scale:g})",
                 fontsize=10)
    fig.tight_layout()
    return fig


def tyre_comparison_figure(cmp):
    """Solid against pneumatic tyres: the acceptable roughness against the scaling factor per tyre
    and exceedance (filled markers: with control at the reference scale), and the weighted PSDs of
    the head's vertical acceleration on the reference floor. ``cmp``: a
    :class:`wmds.studies.TyreComparison`."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.4))
    styles = ("-", "--", ":", "-.")
    for i, tyre in enumerate(cmp.tyres):
        for k, e in enumerate(cmp.exceedances):
            sel = sorted((r for r in cmp.floors if r.tyre == tyre and r.control == "none" and r.exceedance == e),
                         key=lambda r: r.scale)
            if sel:
                ax1.semilogy([r.scale for r in sel], [r.roughness_coefficient_m3 * 1e6 for r in sel],
                             "o" + styles[k % len(styles)], color=f"C{i}", label=f"{tyre}, exceedance {e:.0%}")
        for j, c in enumerate(sorted({r.control for r in cmp.floors if r.control != "none"})):
            sel = [r for r in cmp.floors if r.tyre == tyre and r.control == c and r.exceedance == cmp.exceedances[0]]
            if sel:
                ax1.semilogy([r.scale for r in sel], [r.roughness_coefficient_m3 * 1e6 for r in sel],
                             "s^v"[j % 3], color=f"C{i}", ms=8, ls="none", mfc="none" if j else f"C{i}",
                             label=f"{tyre}, {c}, exceedance {cmp.exceedances[0]:.0%}")
    xs = sorted({r.scale for r in cmp.floors})
    ax1.set_xlim(xs[0] - 0.1, xs[-1] + 0.1)
    ax1.set_xlabel("motion scaling factor s")
    ax1.set_ylabel("acceptable roughness coefficient, cm³")
    ax1.set_title(f"{cmp.design}: acceptable floor per tyre")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=7)
    for i, tyre in enumerate(cmp.tyres):
        p = cmp.psd.get(tyre)
        if p is None:
            continue
        keep = (p.f_hz >= 0.5) & (p.f_hz <= 80.0)
        ax2.loglog(p.f_hz[keep], p.z_m2ps4_per_hz[keep], color=f"C{i}", lw=1.0, label=f"{tyre}: z at the head (Wk)")
    ax2.set_xlabel("frequency, Hz")
    ax2.set_ylabel("weighted PSD, (m/s²)²/Hz")
    ax2.set_title(f"on the reference floor ({cmp.reference_roughness_coefficient_m3 * 1e6:.3g} cm³, "
                  f"s = {cmp.reference_scale:g})")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig
