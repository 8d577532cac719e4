"""Latency of the virtual prototype: physics of the re-orientation, the study and the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from wmds.cli import main
from wmds.design import load_design
from wmds.latency import (
    CASES,
    STEER_90DEG_REQUIREMENT_S,
    LatencyCondition,
    LatencyParams,
    latency_study,
    latency_summary_for_report,
    run_condition,
)
from wmds.latency._vehicle import relaxed_steering_step
from wmds.platform import SteeringDrive
from wmds.scenario import SingleTrackParams

MORPHEUS = load_design("morpheus")
CLEAN = LatencyParams(noise_rms_mps2=0.0, repetitions=1, window_s=0.6)  # noise-free, short


def standstill_lateral(design, misalignment_rad, amplitude=2.0, params=CLEAN):
    """Lateral (y) step at standstill with the wheels ``misalignment_rad`` off the demand."""
    cond = LatencyCondition("2", "step", "lateral", amplitude, 0.0, wheel_angle_rad=math.pi / 2 - misalignment_rad,
                            heading_offset_rad=math.pi / 2)
    return run_condition(design, cond, params)


def with_steering_time(design, t90):
    wu = design.wheel_unit
    steering = wu.steering.model_copy(update={"step_90deg_time_s": t90})
    return design.model_copy(update={"wheel_unit": wu.model_copy(update={"steering": steering})})


def steer_acc_max(design):
    """The steering drive's torque limit over its inertia (docs/platform-dynamics.md)."""
    return SteeringDrive.from_design(design).acceleration_max_radps2


def test_latency_grows_with_wheel_misalignment_at_standstill():
    runs = [standstill_lateral(MORPHEUS, math.radians(m)).entry for m in (0, 30, 60, 90)]
    assert [r["case"] for r in runs] == ["2.1.2"] * 4
    i50 = [r["iacl50_s"] for r in runs]
    ig = [r["iaclgain_s"] for r in runs]
    assert all(b > a for a, b in zip(i50, i50[1:])), i50
    assert all(b >= a for a, b in zip(ig, ig[1:])), ig
    # aligned wheels push at once: the drive lag and the filter only (well below the 90 deg case)
    assert i50[0] < 0.5 * i50[-1]


def test_reorientation_is_bounded_below_by_the_time_optimal_steering_step():
    run = standstill_lateral(MORPHEUS, math.pi / 2)
    e = run.entry
    theta = math.pi / 2
    # |steering acceleration| <= a_max of the drive; the platform's yaw reaction (about 3.5 rad/s^2)
    # and the aligning moment at standstill add well under 2 %; bore friction only slows it
    a_eff = 1.02 * steer_acc_max(MORPHEUS)
    # fastest entry into the +-2 % band that still stops inside it: accelerate, then brake to the
    # speed from which braking stops within 4 % of theta: (2 sqrt(1.02) - sqrt(0.08)) sqrt(theta/a)
    bound = (2 * math.sqrt(1.02) - math.sqrt(0.08)) * math.sqrt(theta / a_eff)
    assert e["steer_settle_s"] >= bound
    # and the model's steering settles within its design time T_90 (+ 5 %: one sample and rounding)
    assert e["steer_settle_s"] <= 1.05 * MORPHEUS.wheel_unit.steering.step_90deg_time_s
    # the wheel never turns faster than full acceleration from rest allows
    t = run.t_s
    turned = np.abs(run.wheel_angle_rad - run.condition.wheel_angle_rad)
    # two samples of slack: the record at t holds the state after the step ending there, and
    # symplectic Euler's delta_k = a dt^2 k (k + 1) / 2 leads the continuous a t^2 / 2 by one sample
    assert np.all(turned <= 0.5 * a_eff * (t + 2e-3) ** 2)
    # The wheels must turn before the cue comes: at the 50 % crossing they have turned by a good
    # part of the 90 deg, and the crossing is no earlier than the time-optimal turn to that angle.
    # It is not later than the aligned cue by the whole re-orientation: the 50 % level comes
    # half-way through the turn (the drive's force along the demand grows as the wheel turns, and
    # the steering reaction yaws the platform, whose tyres then push sideways).
    aligned = standstill_lateral(MORPHEUS, 0.0).entry
    k = int(np.searchsorted(t, e["iacl50_s"]))
    assert turned[k] > math.radians(30)
    assert e["iacl50_s"] >= math.sqrt(2 * turned[k] / a_eff)
    assert 0.0 < e["iacl50_s"] - aligned["iacl50_s"] < e["steer_settle_s"]


def test_time_optimal_90deg_step_meets_the_requirement():
    # bang-bang without the (non-binding) rate limit: 2 sqrt(theta / a_max) = f T_90 (f = 0.93 in
    # the preset), under the 0.1 s of the MORPHEUS table; the simulated re-orientations at
    # standstill (bore torque acting, the platform's yaw reaction) settle within it too
    s = latency_summary_for_report(MORPHEUS)
    sd = MORPHEUS.wheel_unit.steering
    assert s.steer_90deg_step_s == pytest.approx(2 * math.sqrt((math.pi / 2) / steer_acc_max(MORPHEUS)), rel=1e-12)
    assert s.steer_90deg_step_s == pytest.approx(sd.step_time_fraction * sd.step_90deg_time_s, rel=1e-9)
    assert s.steer_90deg_requirement_s == STEER_90DEG_REQUIREMENT_S == 0.1
    assert s.steer_90deg_step_s < s.steer_90deg_requirement_s
    assert s.steer_90deg_measured_s is not None and s.steer_90deg_measured_s < s.steer_90deg_requirement_s


def test_steering_limited_delay_scales_with_the_steering_time():
    # with instantaneous drive and tyres the re-orientation phase would scale exactly with T_90
    # (all steering accelerations ~ 1/T_90^2); bore friction takes a larger share of the weaker
    # drive, so doubling T_90 at least nearly doubles the delay (10 % for the unscaled ~5 ms lags)
    slow = with_steering_time(MORPHEUS, 0.2)
    delay = []
    for d in (MORPHEUS, slow):
        misaligned, aligned = standstill_lateral(d, math.pi / 2).entry, standstill_lateral(d, 0.0).entry
        delay.append(misaligned["iacl50_s"] - aligned["iacl50_s"])
    assert delay[1] >= 1.8 * delay[0]


def test_lateral_step_at_speed_is_read_on_the_lateral_axis():
    cond = LatencyCondition("2a", "step", "lateral", -2.0, 2.0)  # to the right, at 2 m/s
    run = run_condition(MORPHEUS, cond, CLEAN)
    e = run.entry
    assert e["case"] == "1.1.1" and e["reached"]
    assert run.clean_mps2[-200:].mean() == pytest.approx(-2.0, rel=0.02)  # tracks the demand
    assert e["cross_axis_peak_mps2"] < 0.1 * 2.0  # hardly any longitudinal cue
    # no platform beats an ideal step read through the same filter
    assert e["iacl50_s"] >= e["ideal_iacl50_s"] > 0.0
    assert e["vehicle_iacl50_s"] == 0.0


def test_relaxed_car_has_no_force_jump_and_the_single_track_steady_state():
    p = SingleTrackParams()
    v, sw = 8.0, math.pi / 2
    t = np.arange(0.0, 4.0, 1e-3)
    car = relaxed_steering_step(v, sw, t, 0.5, params=p)
    delta = sw / p.steering_ratio
    l, k = p.wheelbase_m, p.understeer_gradient_rad_per_mps2
    assert car["yaw_rate_radps"][-1] == pytest.approx(v * delta / (l + k * v * v), rel=2e-3)  # r/delta
    assert car["a_y_mps2"][-1] == pytest.approx(v * car["yaw_rate_radps"][-1], rel=2e-3)  # steady circle
    # the unrelaxed model jumps to c_f delta / m at once; relaxed, after 1 ms (8 mm of travel):
    # at most c_f delta / m * (v dt / sigma)
    jump = p.c_f_npr * delta / p.mass_kg
    assert abs(car["a_y_mps2"][501]) <= jump * v * 1e-3 / 0.5 * 1.01


def test_quick_study_keys_verdict_and_worst_case():
    s = latency_study(MORPHEUS, quick=True)
    json.dumps(s.to_dict(), allow_nan=False)
    assert set(s.per_case) == set(CASES) and len(CASES) == 7  # the campaign reaches all seven cases
    # each condition lands in the case its state defines: same heading (offset <= 0.1 rad),
    # lateral demand, moving (>= 0.1 m/s); 2.2 splits at the standstill limit like 2.1
    for e in s.cases:
        same, moving = abs(math.radians(e.heading_offset_deg)) <= 0.1, e.speed_mps >= 0.1
        lateral = e.direction == "lateral"
        want = (("1.1.1" if moving else "1.1.2") if lateral else "1.2") if same else (
            ("2.1." if lateral else "2.2.") + ("1" if moving else "2"))
        assert e.case == want, e.condition
    assert s.worst_case == "2.1.2"  # the spec's worst case: standstill, wheels 90 deg off
    v = s.verdict
    assert v.not_reached == () and v.passed == (v.iacl50_margin_s >= 0 and v.iaclgain_margin_s >= 0)
    assert set(v.to_dict()["lower_limit"]) >= {"visual_latency_s", "fastest_iaclgain_s", "margin_s", "pass"}
    assert [r.condition for r in s.comparison.rows][0] == "standstill"
    assert s.hexapod_dead_time_included is False
    # the parameters come along, so the figure can redraw the worst condition as it ran
    assert LatencyParams(**{k: tuple(x) if isinstance(x, list) else x
                            for k, x in json.loads(json.dumps(s.to_dict()["params"])).items()}) == LatencyParams.quick()
    # the simulator's worst IACL_50% is at least the unavoidable part: the filter's delay of an
    # ideal step (no platform beats an ideal step read through the same filter)
    assert s.worst_iacl50_s >= max(e.ideal_iacl50_s for e in s.cases if e.kind == "step")
    for e in s.cases:
        if e.reached:
            assert e.iacl50_max_s >= e.iacl50_s and e.iaclgain_max_s >= e.iaclgain_s >= e.iaclgain_min_s


def test_a_step_the_platform_cannot_reach_fails_the_verdict():
    # 25 m/s^2 lies far beyond the tyres' friction (mu = 0.8: at most about 7.8 m/s^2), so its
    # 50 % level (12.5 m/s^2) is never reached: infinite latency, whatever the other conditions
    s = latency_study(MORPHEUS, params=LatencyParams.quick(amplitudes_mps2=(2.0, 25.0), repetitions=2))
    json.dumps(s.to_dict(), allow_nan=False)
    v = s.verdict
    assert v.passed is False
    assert v.iacl50_worst_s is None and v.iacl50_margin_s is None and s.worst_iacl50_s is None
    missed = [nr for nr in v.not_reached if nr.amplitude_mps2 == 25.0]
    assert missed and all(nr.peak_mps2 < 0.8 * 9.81 < 12.5 for nr in missed)
    assert all(nr.repetitions_reached == 0 for nr in missed)
    assert any(d.not_reached > 0 and d.wmds_iacl50_max_s is None for d in s.per_case.values())


def test_one_repetition_missing_a_crossing_makes_the_condition_not_reached(monkeypatch):
    import wmds.latency._study as study

    calls = []

    def noise(n, rms, rng):  # repetition 1 only: a strong negative drift from the step on
        calls.append(n)
        x = np.zeros(n)
        if len(calls) == 2:  # lead 0.3 s = window 0.3 s: the step is the middle sample
            x[n // 2:] = -np.linspace(0.0, 50.0, n - n // 2)
        return x

    monkeypatch.setattr(study, "measurement_noise", noise)
    cond = LatencyCondition("2a", "step", "longitudinal", 2.0, 0.0)
    e = run_condition(MORPHEUS, cond, LatencyParams(repetitions=3, window_s=0.3)).entry
    assert e["measurable"] and not e["reached"] and e["repetitions_reached"] == 2
    assert e["iacl50_max_s"] is None  # its worst repetition is infinitely late
    assert e["raw_iacl50_s"] is not None  # the platform itself does reach the level


def test_aligned_longitudinal_onset_is_bounded_by_the_drive_torque_lag():
    # At standstill with aligned wheels the force along the demand is at most the drive torque
    # over the rolling radius (spin-up of the wheel and slip build-up only take from it). The
    # torque follows its command through a first-order lag tau; in the first milliseconds the
    # command is the step's feed-forward (the velocity error, hence the feedback, is still ~0),
    # so the acceleration is at most A (1 - exp(-t / tau)) and reaches A / 2 no earlier than
    # tau ln 2, plus one sample (the step acts in the simulation step ending at t_step).
    # (With a much slower drive, tau = 50 ms, the feedback builds up and overdrives the command,
    # so this is a bound for the design's fast drive, not for any tau.)
    tau = MORPHEUS.wheel_unit.drive.torque_lag_s
    e = run_condition(MORPHEUS, LatencyCondition("2a", "step", "longitudinal", 2.0, 0.0), CLEAN).entry
    assert e["case"] == "1.2"
    assert e["raw_iacl50_s"] >= tau * math.log(2) + 1e-3
    assert e["raw_iaclgain_s"] >= tau * math.log(1 / (1 - 0.2 / 2.0)) + 1e-3
    # the lower limit is read on this unfiltered signal: the filter only delays a rising cue
    assert e["onset_iaclgain_s"] == e["raw_iaclgain_s"] < e["iaclgain_s"]


def test_cli_latency_json_and_text(capsys, tmp_path):
    out_file = tmp_path / "latency.json"
    code = main(["latency", "--quick", "--json", "--out", str(out_file)])
    data = json.loads(capsys.readouterr().out)
    assert code == 0
    for key in ("cases", "worst_case", "worst_iacl50_s", "worst_iaclgain_s", "steer_90deg_step_s", "verdict",
                "comparison"):
        assert key in data
    entry = data["cases"][0]
    for key in ("case", "campaign", "amplitude_mps2", "speed_mps", "iacl50_s", "iacl50_max_s", "iaclgain_s",
                "iaclgain_max_s"):
        assert key in entry
    assert json.loads(out_file.read_text())["worst_case"] == data["worst_case"]
    code = main(["latency", "--quick"])
    text = capsys.readouterr().out
    assert code == 0 and "worst case" in text and "verdict" in text
    code = main(["latency", "--design", "no-such-design"])
    assert code == 1 and "error:" in capsys.readouterr().err


def test_parameter_errors_say_what_is_wrong():
    from wmds._errors import ParameterError

    with pytest.raises(ParameterError, match="Nyquist"):
        LatencyParams(filter_cutoff_hz=600.0)
    with pytest.raises(ParameterError, match="misalignments_rad"):
        LatencyParams(misalignments_rad=(math.pi,))
    with pytest.raises(ParameterError, match="kind"):
        LatencyCondition("1", "ramp", "lateral", 1.0, 0.0)
    with pytest.raises(ParameterError, match="positive speed"):
        LatencyCondition("2b", "steering", "lateral", 0.0, 0.0)


# the keys of `wmds latency --json` before the result became a dataclass
STUDY_KEYS = {"design", "quick", "params", "signal", "cases", "per_case", "worst_case", "worst_iacl50_s",
              "worst_condition", "worst_gain_case", "worst_iaclgain_s", "steer_90deg_step_s", "steer_90deg_measured_s",
              "steer_90deg_requirement_s", "verdict", "comparison", "filter", "noise_rms_mps2", "repetitions",
              "gain_threshold_mps2", "hexapod_dead_time_s", "hexapod_dead_time_included", "elapsed_s"}
CASE_KEYS = {"case", "campaign", "kind", "direction", "amplitude_mps2", "speed_mps", "misalignment_deg",
             "heading_offset_deg", "measurable", "reached", "repetitions_reached", "iacl50_s", "iacl50_max_s",
             "iaclgain_s", "iaclgain_min_s", "iaclgain_max_s", "vehicle_iacl50_s", "vehicle_iaclgain_s", "ideal_iacl50_s",
             "ideal_iaclgain_s", "raw_iacl50_s", "raw_iaclgain_s", "onset_iaclgain_s", "peak_mps2",
             "cross_axis_peak_mps2", "beyond_friction", "steer_settle_s", "condition"}
VERDICT_KEYS = {"pass", "iacl50_limit_s", "iacl50_worst_s", "iacl50_margin_s", "iaclgain_limit_s", "iaclgain_worst_s",
                "iaclgain_margin_s", "not_reached", "not_measurable", "lower_limit", "basis"}


def test_study_and_summary_have_the_json_keys():
    params = LatencyParams.quick(amplitudes_mps2=(2.0,), speeds_mps=(0.0, 2.0), misalignments_rad=(0.0,),
                                 heading_offsets_rad=(), repetitions=1, window_s=0.6)
    out = latency_study(MORPHEUS, params=params).to_dict()
    assert set(out) == STUDY_KEYS
    assert set(out["cases"][0]) == CASE_KEYS
    assert set(out["verdict"]) == VERDICT_KEYS
    assert set(out["verdict"]["lower_limit"]) == {"visual_latency_s", "fastest_iaclgain_s", "fastest_case",
                                                  "margin_s", "pass"}
    assert set(out["comparison"]) == {"rows", "car_lateral_response_s", "wmds_worst_lateral_iacl50_s"}
    assert set(out["filter"]) == {"kind", "order", "cutoff_hz", "group_delay_s", "compensated"}
    assert set(out["worst_condition"]) == set(out["cases"][0]["condition"]) == {
        "campaign", "kind", "direction", "amplitude_mps2", "speed_mps", "course_rad", "wheel_angle_rad",
        "heading_offset_rad"}
    json.dumps(out, allow_nan=False)
    # the report's summary: these keys of the study (the quick campaign)
    summary = latency_summary_for_report(MORPHEUS).to_dict()
    assert set(summary) == {"design", "quick", "worst_case", "worst_iacl50_s", "worst_gain_case", "worst_iaclgain_s",
                            "steer_90deg_step_s", "steer_90deg_measured_s", "steer_90deg_requirement_s", "verdict",
                            "comparison", "per_case", "worst_condition", "filter", "gain_threshold_mps2", "params",
                            "elapsed_s"}
