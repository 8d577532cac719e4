"""The wheel unit's drives on their own rig: the steering drive (position loop, rate loop,
torque limit; tuned from the design's 90 deg step time) and the wheel drive (inertia, limits)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds import DesignError
from wmds.design import load_design
from wmds.platform import SteeringDrive, WheelDrive, steering_step_time

D = load_design("morpheus")
DRIVE = SteeringDrive.from_design(D)
SD = D.wheel_unit.steering


def _with_steering(**changes):
    st = SD.model_copy(update=changes)
    return D.model_copy(update={"wheel_unit": D.wheel_unit.model_copy(update={"steering": st})})


def _step(drive, angle, t_end=0.4, dt=1e-3, external=0.0):
    n = int(round(t_end / dt))
    t = np.arange(1, n + 1) * dt
    return drive.simulate(t, {"delta_ref_rad": np.full(n, angle), "external_torque_nm": np.full(n, external)})


def test_tuning_from_the_step_time():
    """acc_max = 4 (pi/2) / (f T_90)^2 makes the bang-bang rest-to-rest 90 deg move take exactly
    f T_90 (2 sqrt(theta / a)); the rate limit (1.25 sqrt(a pi/2)) lies above the bang-bang peak
    rate sqrt(a pi/2), so it does not lengthen the move. Gains scale with 1/T_90. (MORPHEUS's
    motor, 240 N m x 5, does not bind: the sizing needs 1090 N m.)"""
    f, t90 = SD.step_time_fraction, SD.step_90deg_time_s
    assert DRIVE.torque_max_nm < SD.motor_peak_torque_nm * SD.gear_ratio
    assert DRIVE.acceleration_max_radps2 == pytest.approx(2 * math.pi / (f * t90) ** 2, rel=1e-12)
    assert DRIVE.step_time_s(math.pi / 2) == pytest.approx(f * t90, rel=1e-12)
    assert DRIVE.rate_max_radps > math.sqrt(DRIVE.acceleration_max_radps2 * math.pi / 2)
    assert DRIVE.torque_max_nm == pytest.approx(SD.inertia_kgm2 * DRIVE.acceleration_max_radps2)
    assert DRIVE.position_gain_1ps * t90 == pytest.approx(SD.position_gain_per_step_time)
    exact = SteeringDrive.from_design(_with_steering(step_time_fraction=1.0))
    assert exact.step_time_s(math.pi / 2) == pytest.approx(t90, rel=1e-12)
    capped = SteeringDrive.from_design(_with_steering(rate_max_radps=10.0))
    assert capped.step_time_s(math.pi / 2) == pytest.approx(
        steering_step_time(math.pi / 2, 10.0, capped.acceleration_max_radps2))


@pytest.mark.parametrize("name", ["morpheus", "morpheus-vd2019", "full-scale"])
def test_preset_meets_the_90deg_step_requirement(name):
    """The MORPHEUS table (feasibility thesis) asks for a 90 deg steering step in under 0.1 s,
    for the prototype and the full-scale concept: the time-optimal step within the drive's
    limits and the simulated rig's 2 % settling both stay under it, and the drive stays within
    its steering motor's peak torque (through the gear ratio) and peak power."""
    from wmds.latency import STEER_90DEG_REQUIREMENT_S

    d = load_design(name)
    sd, drive = d.wheel_unit.steering, SteeringDrive.from_design(d)
    assert STEER_90DEG_REQUIREMENT_S == 0.1
    assert drive.step_time_s(math.pi / 2) == pytest.approx(0.093, rel=1e-9)  # f = 0.93, T_90 = 0.1 s
    assert drive.step_time_s(math.pi / 2) < STEER_90DEG_REQUIREMENT_S
    assert drive.settle_time_s(math.pi / 2) < STEER_90DEG_REQUIREMENT_S
    assert drive.torque_max_nm <= sd.motor_peak_torque_nm * sd.gear_ratio
    assert drive.step_peak_power_w(math.pi / 2) <= sd.motor_peak_power_w
    # the peak power of the bang-bang move: T_max sqrt(a_max theta) (the rate limit lies above)
    assert drive.step_peak_power_w(math.pi / 2) == pytest.approx(
        drive.torque_max_nm * math.sqrt(drive.acceleration_max_radps2 * math.pi / 2))


def test_a_motor_too_weak_for_the_sizing_lengthens_the_step_physically():
    """Pure inertia with the motor's torque binding: a_max = T_motor i / J, and the step takes the
    bang-bang time 2 sqrt(theta / a_max) = 2 sqrt(theta J / (T_motor i)), whatever T_90 asks.
    MORPHEUS with 1.5 kg m^2 read as the wheel unit alone plus the EMRAX rotor (0.0421 x 5^2):
    J = 2.55 kg m^2, 115.6 ms, beyond the 0.1 s requirement (docs/platform-dynamics.md)."""
    j = 1.5 + 0.0421 * 5.0 ** 2
    slow = SteeringDrive.from_design(_with_steering(inertia_kgm2=j))
    theta = math.pi / 2
    assert slow.acceleration_max_radps2 == pytest.approx(240.0 * 5.0 / j)
    assert slow.torque_max_nm == pytest.approx(240.0 * 5.0)
    assert slow.step_time_s(theta) == pytest.approx(2 * math.sqrt(theta * j / 1200.0), rel=1e-12)
    assert slow.step_time_s(theta) == pytest.approx(0.1156, abs=1e-4) and slow.step_time_s(theta) > 0.1
    # four times the inertia, twice the time (torque-bound); the simulated drive is no faster
    slower = SteeringDrive.from_design(_with_steering(inertia_kgm2=4 * j))
    assert slower.step_time_s(theta) == pytest.approx(2 * slow.step_time_s(theta), rel=1e-12)
    res = _step(slower, theta, t_end=1.0, dt=2.5e-4)
    d = res["delta_rad"]
    assert res.t_s[np.argmax(d >= theta * (1 - 1e-6))] >= slower.step_time_s(theta) - 5e-4
    assert np.abs(res["torque_nm"]).max() <= 1200.0 * (1 + 1e-12)
    # an independent integration of the bang-bang move of the pure inertia: +T for half the
    # time, -T for the other half, ends at rest at theta
    n = 20000
    t_opt = slow.step_time_s(theta)
    h = t_opt / n
    acc = np.where(np.arange(n) < n // 2, 1200.0 / j, -1200.0 / j)
    rate = np.cumsum(acc) * h
    angle = np.sum(rate) * h
    assert angle == pytest.approx(theta, rel=1e-3) and abs(rate[-1]) < 1e-9


def test_the_motor_power_caps_the_rate():
    """With a small peak power the rate limit is the corner speed P / T_max, and the move turns
    into accelerate-cruise-decelerate: theta / rate + rate / a."""
    weak = SteeringDrive.from_design(_with_steering(motor_peak_power_w=10.0e3))
    assert weak.rate_max_radps == pytest.approx(10.0e3 / weak.torque_max_nm)
    assert weak.step_time_s(math.pi / 2) == pytest.approx(
        math.pi / 2 / weak.rate_max_radps + weak.rate_max_radps / weak.acceleration_max_radps2)
    assert weak.step_time_s(math.pi / 2) > DRIVE.step_time_s(math.pi / 2)
    # without the motor's envelope the drive is the sizing alone (the schema's defaults: None)
    free = SteeringDrive.from_design(_with_steering(motor_peak_torque_nm=None, motor_peak_power_w=None))
    assert free == DRIVE


@pytest.mark.parametrize("dt", [1e-3, 2.5e-4])
def test_step_is_no_faster_than_time_optimal_and_within_limits(dt):
    """A real drive cannot beat the bang-bang time; it respects its rate and torque limits and
    settles (2 %) within T_90 without overshoot, at any simulation step (the rate loop is
    discretised exactly). The drive reaches theta still turning at w_c (it overshoots by
    0.2 %, the rate loop's lag): from rest with |acc| <= a that takes at least
    (2 sqrt(a theta + w_c^2 / 2) - w_c) / a, the rest-to-rest time 2 sqrt(theta / a) at w_c = 0."""
    res = _step(DRIVE, math.pi / 2, dt=dt)
    d = res["delta_rad"]
    assert np.any(d >= math.pi / 2 * (1 - 1e-6))
    k = int(np.argmax(d >= math.pi / 2 * (1 - 1e-6)))
    a, wc = DRIVE.acceleration_max_radps2, float(res["delta_rate_radps"][k])
    assert 0.0 <= wc < 0.1 * DRIVE.rate_max_radps
    t_min = (2 * math.sqrt(a * math.pi / 2 + wc * wc / 2) - wc) / a
    assert t_min <= DRIVE.step_time_s(math.pi / 2) * (1 + 1e-12)
    assert res.t_s[k] >= t_min - 2 * dt  # semi-implicit Euler leads by < 1 step
    assert np.abs(res["delta_rate_radps"]).max() <= DRIVE.rate_max_radps * (1 + 1e-9)
    assert np.abs(res["torque_nm"]).max() <= DRIVE.torque_max_nm * (1 + 1e-12)
    bad = np.nonzero(np.abs(d - math.pi / 2) > 0.02 * math.pi / 2)[0]
    assert (bad[-1] + 1) * dt <= SD.step_90deg_time_s
    assert d.max() < 1.01 * math.pi / 2


def test_holding_an_external_torque():
    """Holding 0 rad against an external torque T below the limit: the drive's torque balances it
    (-T) and the wheel unit gives way by e = T / (J kv_d kp), the static stiffness of the cascade
    (kv_d = (1 - exp(-kv dt)) / dt, the discretised rate gain)."""
    dt = 1e-3
    torque = 0.3 * DRIVE.torque_max_nm
    res = _step(DRIVE, 0.0, t_end=1.0, dt=dt, external=torque)
    kv_d = -math.expm1(-DRIVE.rate_gain_1ps * dt) / dt
    assert res["torque_nm"][-1] == pytest.approx(-torque, rel=1e-6)
    assert res["delta_rad"][-1] == pytest.approx(torque / (DRIVE.inertia_kgm2 * kv_d * DRIVE.position_gain_1ps),
                                                 rel=1e-6)
    # beyond the torque limit it cannot hold: the drive saturates and the net 0.2 T_max turns the
    # unit away at 0.2 acc_max (rate grows linearly in time)
    lost = _step(DRIVE, 0.0, t_end=0.5, dt=dt, external=1.2 * DRIVE.torque_max_nm)
    np.testing.assert_allclose(lost["torque_nm"][-10:], -DRIVE.torque_max_nm)
    assert lost["delta_rate_radps"][-1] == pytest.approx(0.2 * DRIVE.acceleration_max_radps2 * 0.5, rel=0.05)


def test_rig_input_is_checked():
    from wmds import ParameterError

    with pytest.raises(ParameterError, match="delta_ref_rad"):
        DRIVE.simulate(np.arange(1, 11) * 1e-3, {"external_torque_nm": np.zeros(10)})
    with pytest.raises(ParameterError, match="shape"):
        DRIVE.simulate(np.arange(1, 11) * 1e-3, {"delta_ref_rad": np.zeros(9)})


def test_wheel_drive_from_the_design():
    """J_w = J_rotor i^2 + J_wheel side; torque limit min(T_motor i, T_gearbox); power limit the
    motor's or the accumulator's share, whichever is smaller."""
    dr = D.wheel_unit.drive
    wd = WheelDrive.from_design(D)
    assert wd.inertia_kgm2 == pytest.approx(dr.rotor_inertia_kgm2 * dr.gear_ratio ** 2 + dr.wheel_side_inertia_kgm2)
    assert wd.inertia_kgm2 == pytest.approx(0.0421 * 25 + 0.15)  # MORPHEUS: EMRAX 228 rotor, ratio 5
    assert wd.torque_max_nm == min(dr.motor_peak_torque_nm * dr.gear_ratio, dr.gearbox_short_torque_nm)
    assert wd.power_max_w <= dr.motor_peak_power_w
    assert wd.torque_lag_s == dr.torque_lag_s
    with pytest.raises(DesignError):
        from wmds.design import design_from_dict
        import tomllib
        from wmds.design import preset_text

        data = tomllib.loads(preset_text("morpheus"))
        data["wheel_unit"]["drive"].update(rotor_inertia_kgm2=0.0, wheel_side_inertia_kgm2=0.0)
        design_from_dict(data)
