"""Pneumatic tyres as rigid rings (SWIFT) in the vertical model, the worn solid tyre, and the tyre
choice: series stiffness, belt modes, the kernel against an independent slow reference, linear
against nonlinear, loss of contact, the effective road under the wheels, the hexapod model on
rings, and the errors a user gets."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wmds import InputFileError, ParameterError
from wmds.design import G, design_from_dict, load_design
from wmds.design._load import preset_text
from wmds.hexapod import HexapodVerticalModel
from wmds.tyre import RigidRingTyre
from wmds.vertical import VerticalModel, VerticalParams, floor_state, modes, simulate_vertical

VD = load_design("morpheus-vd2019")
TYRE = RigidRingTyre.shipped()


# ------------------------------------------------------------------ the shipped 205/60R15


def test_shipped_tyre_has_the_spec_values():
    """06-hexapod.md: the TNO 205/60R15 91V at 2.2 bar."""
    spec = {"fnomin_n": 4000.0, "unloaded_radius_m": 0.3135, "inflation_pressure_pa": 2.2e5,
            "vertical_stiffness_npm": 209651.5, "belt_mass_kg": 7.698, "belt_ixx_kgm2": 0.3519,
            "belt_iyy_kgm2": 0.4889, "freq_long_hz": 76.63, "freq_lat_hz": 41.47, "freq_yaw_hz": 53.46,
            "freq_windup_hz": 67.73, "damp_long": 0.04881, "damp_lat": 0.005, "damp_yaw": 0.1,
            "damp_windup": 0.05157, "ellips_shift": 0.8328, "ellips_length": 1.4634, "ellips_height": 0.9551,
            "ellips_order": 1.5257, "ellips_max_step_m": 0.025}
    for name, value in spec.items():
        assert getattr(TYRE, name) == value, name


def test_series_static_stiffness_is_the_vertical_stiffness():
    """Sidewall and residual spring in series give VERTICAL_STIFFNESS at the nominal load: the
    slope of the total static deflection, by central differences (not the closed form)."""
    for tyre in (TYRE, replace(TYRE, q_fz2=0.0), replace(TYRE, q_fz2=40.0)):
        df = 1.0
        slope = 2 * df / (tyre.deflection_m(tyre.fnomin_n + df) - tyre.deflection_m(tyre.fnomin_n - df))
        assert slope == pytest.approx(tyre.vertical_stiffness_npm, rel=1e-6)
        # the residual polynomial carries FNOMIN at its own deflection
        assert tyre.residual_force_n(tyre.residual_deflection_m(tyre.fnomin_n)) == pytest.approx(tyre.fnomin_n)
    # progressive: stiffer above the nominal load with Q_FZ2 > 0
    assert TYRE.stiffness_npm(2 * TYRE.fnomin_n) > TYRE.vertical_stiffness_npm > TYRE.stiffness_npm(0.5 * TYRE.fnomin_n)


def test_belt_stiffnesses_reproduce_the_stated_frequencies():
    k = TYRE.belt_stiffnesses()
    for key, inertia, f in (("vertical_npm", TYRE.belt_mass_kg, 76.63), ("lateral_npm", TYRE.belt_mass_kg, 41.47),
                            ("camber_nmprad", TYRE.belt_ixx_kgm2, 53.46), ("windup_nmprad", TYRE.belt_iyy_kgm2, 67.73)):
        assert math.sqrt(k[key] / inertia) / (2 * math.pi) == pytest.approx(f, rel=1e-12)


def test_belt_mode_of_the_assembled_model():
    """With a (nearly) immovable body the ring's vertical mode in contact is
    sqrt(w_long^2 + c_r / m_b): the sidewall of the stated frequency plus the residual spring."""
    vp = VerticalParams.from_design(VD, "pneumatic")
    # the same static load on each tyre (g scaled down), so the residual tangent is the same
    heavy = replace(vp, mass_kg=1e9, inertia_pitch_kgm2=1e9, inertia_roll_kgm2=1e9, g=vp.g * vp.mass_kg / 1e9)
    belt = [m for m in modes(heavy) if m.name.startswith("belt")]
    assert len(belt) == 3
    k_r = vp.ring.residual_stiffness_npm(vp.static_load_n)
    expected = math.sqrt((2 * math.pi * 76.63) ** 2 + k_r / vp.ring.mass_kg) / (2 * math.pi)
    for m in belt:
        assert m.frequency_hz == pytest.approx(expected, rel=1e-4)


def test_body_modes_on_rings():
    """Heave on three units of the series stiffness, the rings' mass included in the body's
    motion: between sqrt(3 k / m) and sqrt(3 k / (m - 3 m_b)); pneumatic: lower frequency and lower
    damping than the solid tyre (06-hexapod.md)."""
    vp = VerticalParams.from_design(VD, "pneumatic")
    heave = modes(vp)[0]
    k = vp.rolling_stiffness_npm
    lo = math.sqrt(3 * k / vp.mass_kg) / (2 * math.pi)
    hi = math.sqrt(3 * k / vp.body_mass_kg) / (2 * math.pi)
    assert lo * 0.995 < heave.frequency_hz < hi * 1.005
    solid = modes(VerticalParams.from_design(VD, "solid"))[0]
    assert heave.frequency_hz < solid.frequency_hz and heave.damping_ratio < solid.damping_ratio


def test_worn_solid_tyre_static_frequency():
    """05-vertical.md: the worn tyre's static-stiffness heave frequency is 13.4 Hz (one third of the
    1050 kg body per tyre); the worn characteristic c2 = 265.9 N/mm, c1 = 443 N/mm^2 gives it."""
    worn = VerticalParams.from_design(VD, "solid-worn")
    static = replace(worn, rolling_factor=1.0)
    assert modes(static)[0].frequency_hz == pytest.approx(13.4, rel=0.005)
    assert modes(worn)[0].frequency_hz == pytest.approx(0.7 * 13.4, rel=0.005)  # rolling factor 0.49


# ------------------------------------------------------------------ the kernel


def _reference_rhs(vp: VerticalParams, h_fn, hd_fn):
    """Plain-Python right-hand side of the body on rigid rings, written from the equations of
    ``wmds.vertical._model`` (not from the kernel)."""
    r = vp.ring
    w = np.asarray(vp.wheel_positions_m)
    t_map = np.column_stack([np.ones(3), -w[:, 0], w[:, 1]])
    m_b = vp.mass_kg - 3 * r.mass_kg
    jy = vp.inertia_pitch_kgm2 - r.mass_kg * np.sum(w[:, 0] ** 2)
    jx = vp.inertia_roll_kgm2 - r.mass_kg * np.sum(w[:, 1] ** 2)
    c1, c2 = r.residual_coefficients
    fs_road = vp.mass_kg * G / 3
    rho_s = (-c2 + math.sqrt(c2 * c2 + 4 * c1 * fs_road)) / (2 * c1)

    def rhs(t, y):
        q, qd, ring, ringd = y[:3], y[3:6], y[6:9], y[9:12]
        zi, zid = t_map @ q, t_map @ qd
        f_sw = r.sidewall_stiffness_npm * (ring - zi) + r.sidewall_damping_nspm * (ringd - zid)  # change from static
        rho = rho_s + h_fn(t) - ring
        f_road = np.where(rho > 0, c1 * rho ** 2 + c2 * rho + r.residual_damping_nspm * (hd_fn(t) - ringd), 0.0)
        f_road = np.maximum(f_road, 0.0)
        gen = t_map.T @ f_sw
        acc = np.array([gen[0] / m_b, gen[1] / jy, gen[2] / jx])
        ring_acc = (f_road - fs_road - f_sw) / r.mass_kg
        return np.concatenate([qd, acc, ringd, ring_acc])

    return rhs


def test_kernel_against_slow_reference():
    """A 2 s run over a smooth two-wheel bump that lifts the rear wheels off and lands them:
    the RK4 kernel at 1 kHz against solve_ivp (tight tolerances) on the reference equations."""
    vp = VerticalParams.from_design(VD, "pneumatic")

    def h_fn(t):
        bump = 0.02 * np.sin(np.pi * np.clip((t - 0.2) / 0.15, 0, 1)) ** 2  # 20 mm, 150 ms
        return np.array([0.0, bump, -bump])

    def hd_fn(t, eps=1e-7):
        return (h_fn(t + eps) - h_fn(t - eps)) / (2 * eps)

    t = np.arange(0, 2.0, 1e-3)
    h = np.array([h_fn(x) for x in t])
    hd = np.array([hd_fn(x) for x in t])
    res = simulate_vertical(vp, t, h, hd)
    ref = solve_ivp(_reference_rhs(vp, h_fn, hd_fn), (0, t[-1]), np.zeros(12), t_eval=t, rtol=1e-9, atol=1e-12,
                    max_step=2e-4)
    assert res.contact_lost > 0  # the bump's trough takes a wheel off the floor
    for j, name in enumerate(("z_m", "pitch_rad", "roll_rad")):
        scale = np.max(np.abs(ref.y[j]))
        assert np.max(np.abs(res[name] - ref.y[j])) < 2e-3 * scale, name


def test_linear_and_nonlinear_agree_at_small_amplitude():
    rng = np.random.default_rng(3)
    n = 20000
    h = np.cumsum(rng.normal(size=(n, 3)) * 2e-7, axis=0)
    t = np.arange(n) * 1e-3
    vp = VerticalParams.from_design(VD, "pneumatic")
    lin = vp.linearised()
    a = simulate_vertical(vp, t, h, initial_state=floor_state(vp, h[0]))
    b = simulate_vertical(lin, t, h, initial_state=floor_state(lin, h[0]))
    for ch in ("z_acc_mps2", "pitch_acc_radps2", "roll_acc_radps2"):
        rms = np.sqrt(np.mean(b[ch] ** 2))
        assert np.sqrt(np.mean((a[ch] - b[ch]) ** 2)) < 0.01 * rms, ch
    # the linearised ring model is exactly linear: twice the floor, twice the response
    b2 = simulate_vertical(lin, t, 2 * h, initial_state=floor_state(lin, 2 * h[0]))
    scale = np.max(np.abs(b["z_acc_mps2"]))
    np.testing.assert_allclose(b2["z_acc_mps2"], 2 * b["z_acc_mps2"], rtol=0, atol=1e-9 * scale)


def test_static_load_and_loss_of_contact():
    """At rest the floor carries m g / 3 per wheel unit; when the floor falls away by 0.1 m the
    wheels leave it (zero load) and the platform with its rings falls freely: its momentum
    (body plus rings, from the state) grows by -m g per second of flight."""
    vp = VerticalParams.from_design(VD, "pneumatic")
    t = np.arange(0, 0.2, 1e-3)
    res = simulate_vertical(vp, t, np.zeros((t.size, 3)))
    np.testing.assert_allclose(res["f1_n"], vp.static_load_n, rtol=1e-12)
    t = np.arange(0, 0.15, 1e-3)  # the body would land again only after about 0.13 s of flight
    drop = np.where(t[:, None] >= 0.05, -0.1, 0.0) * np.ones((1, 3))
    res = simulate_vertical(vp, t, drop, np.zeros_like(drop))
    assert np.all(res["f1_n"][t >= 0.05] == 0.0) and res.contact_lost > 0
    st = res.state
    momentum = vp.body_mass_kg * st["z_rate_mps"] + vp.ring.mass_kg * np.sum(st["ring_z_rate_mps"])
    flight = t[-1] - 0.05
    assert momentum == pytest.approx(-vp.mass_kg * vp.g * flight, rel=0.02)  # +-1 step of 1 ms in 99 ms


def test_rigid_ring_sign_raised_front_floor():
    """Floor raised under the front wheel (+x): the body settles on the plane through the raised
    point, pitched nose up (pitch < 0, ISO 8855: positive nose down); a short bump there first
    loads that wheel more."""
    vp = VerticalParams.from_design(VD, "pneumatic")
    t = np.arange(0, 4.0, 1e-3)
    h = np.zeros((t.size, 3))
    h[:, 0] = 0.005 * np.clip(t / 0.5, 0, 1)
    res = simulate_vertical(vp, t, h)
    from wmds._geometry import plane_through

    expected = plane_through(vp.wheel_positions_m, [0.005, 0.0, 0.0])[1]
    assert expected < 0
    assert np.mean(res["pitch_rad"][t > 3.0]) == pytest.approx(expected, rel=0.02)
    bump = np.zeros((t.size, 3))
    bump[:, 0] = 0.001 * np.sin(np.pi * np.clip((t - 0.1) / 0.02, 0, 1)) ** 2
    res = simulate_vertical(vp, t, bump)
    first = np.flatnonzero(np.abs(res["f1_n"] - vp.static_load_n) > 1.0)[0]
    assert res["f1_n"][first] > vp.static_load_n


# ------------------------------------------------------------------ the hexapod model on rings


def test_hexapod_model_without_control_is_the_vertical_model_on_rings():
    """Hexapod held neutral ("none"): the bottom plate moves as the tyre-sprung model on the same
    rings (the hexapod's reaction is zero)."""
    model = HexapodVerticalModel.from_design(VD, control="none", tire="pneumatic", limits=False)
    rng = np.random.default_rng(5)
    n = 3000
    h = np.cumsum(rng.normal(size=(n, 3)) * 1e-6, axis=0)
    t = np.arange(n) * 1e-3
    inputs = {f"h{i + 1}_m": h[:, i] for i in range(3)}
    a = model.simulate(t, inputs, model.floor_state(h[0]))
    vm = VerticalModel(model.vertical)
    b = vm.simulate(t, inputs, vm.floor_state(h[0]))
    for ch in ("z_m", "pitch_rad", "z_acc_mps2"):
        np.testing.assert_allclose(a[ch], b[ch], rtol=1e-9, atol=1e-12)


# ------------------------------------------------------------------ choices and errors


def test_tyre_choices_and_errors(tmp_path):
    assert VerticalParams.from_design(VD, "design").ring is None
    full = load_design("full-scale")
    vp = VerticalParams.from_design(full, "design")
    assert vp.ring is not None and vp.ring.tyres == 2  # twin pneumatic tyres
    with pytest.raises(ParameterError, match="worn"):
        VerticalParams.from_design(full, "solid-worn")
    bad = tmp_path / "bad.tir"
    bad.write_text((TYRE_TEXT := _shipped_text()).replace("BELT_MASS                = 7.698", ""))
    with pytest.raises(InputFileError, match="BELT_MASS"):
        VerticalParams.from_design(VD, str(bad))
    bad.write_text(TYRE_TEXT.replace("FREQ_LONG                = 76.63", "FREQ_LONG = 'fast'"))
    with pytest.raises(InputFileError, match=r"line \d+: FREQ_LONG must be a number"):
        RigidRingTyre.from_tir(bad)
    bad.write_text(TYRE_TEXT.replace("FREQ_LONG                = 76.63", "FREQ_LONG = 10"))
    with pytest.raises(InputFileError, match="sidewall stiffness"):
        RigidRingTyre.from_tir(bad)


def _shipped_text() -> str:
    from importlib import resources

    return (resources.files("wmds.tyre") / "data" / "tno_205_60r15.tir").read_text()


def test_schema_requires_a_property_file_for_pneumatic_tyres():
    import tomllib

    data = tomllib.loads(preset_text("full-scale"))
    del data["wheel_unit"]["tyre"]["property_file"]
    with pytest.raises(Exception, match="property_file"):
        design_from_dict(data)
    data = tomllib.loads(preset_text("morpheus"))
    del data["wheel_unit"]["tyre"]["worn_static_c2_npm"]
    with pytest.raises(Exception, match="worn"):
        design_from_dict(data)
