"""The case classifier on constructed states: every case of the spec."""

from __future__ import annotations

import math

import pytest

from wmds._errors import ParameterError
from wmds.latency import CASE_DESCRIPTIONS, CASES, classify_case

X, Y = 0.0, math.pi / 2  # demand along x (longitudinal) or y (lateral) of the platform


@pytest.mark.parametrize(
    "speed, demand, wheels, offset, case",
    [
        (3.0, Y, 0.0, 0.0, "1.1.1"),               # same heading, lateral at speed
        (0.0, Y, 0.0, 0.0, "1.1.2"),               # same heading, lateral at standstill
        (0.05, -Y, 0.0, 0.0, "1.1.2"),             # creeping counts as near standstill
        (3.0, X, 0.0, 0.0, "1.2"),                 # same heading, longitudinal
        (0.0, math.pi, 0.0, 0.0, "1.2"),           # braking is longitudinal too
        (3.0, Y, -0.5, 0.5, "2.1.1"),              # washout turned the platform, at speed
        (0.0, Y, 0.0, math.pi / 2, "2.1.2"),       # the worst case: wheels 90 deg off
        (3.0, X, 0.5, -0.5, "2.2"),
        (0.0, X, Y, math.pi / 2, "2.2"),
    ],
)
def test_every_case(speed, demand, wheels, offset, case):
    c = classify_case(speed, demand, [wheels] * 3, offset)
    assert c.case == case
    assert c.description == CASE_DESCRIPTIONS[case]
    assert c.same_heading == case.startswith("1.")
    assert c.lateral == (case.startswith("1.1") or case.startswith("2.1"))


def test_every_case_is_listed_with_the_worst_last():
    assert set(CASES) == set(CASE_DESCRIPTIONS) and CASES[-1] == "2.1.2"


def test_misalignment_is_folded_to_at_most_90_degrees():
    # wheels 90 deg off the demand: the worst; 120 deg off is 60 deg the other way (drive reversed)
    assert classify_case(0.0, Y, 0.0, 0.0).misalignment_rad == pytest.approx(math.pi / 2)
    assert classify_case(0.0, Y, math.radians(-30), 0.0).misalignment_rad == pytest.approx(math.radians(60))
    assert classify_case(0.0, Y, math.radians(210), 0.0).misalignment_rad == pytest.approx(math.radians(60))
    assert classify_case(0.0, Y, Y + 2 * math.pi, 0.0).misalignment_rad == pytest.approx(0.0, abs=1e-12)
    # the largest over the wheels counts
    assert classify_case(0.0, X, [0.0, 0.2, -0.4], 0.0).misalignment_rad == pytest.approx(0.4)


def test_heading_offset_wraps_and_tolerances_apply():
    assert classify_case(3.0, Y, 0.0, 2 * math.pi + 0.01).same_heading
    assert classify_case(3.0, Y, 0.0, 0.05, heading_tolerance_rad=0.02).case == "2.1.1"
    assert classify_case(0.3, Y, 0.0, 0.0, standstill_speed_mps=0.5).case == "1.1.2"
    assert classify_case(0.3, Y, 0.0, 0.0).case == "1.1.1"  # default limit 0.1 m/s


def test_bad_states_raise():
    with pytest.raises(ParameterError):
        classify_case(-1.0, Y, 0.0, 0.0)
    with pytest.raises(ParameterError):
        classify_case(1.0, Y, [], 0.0)
    with pytest.raises(ParameterError):
        classify_case(1.0, math.nan, 0.0, 0.0)
