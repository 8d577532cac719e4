"""The case classifier on constructed states: every one of the spec's seven cases."""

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
        (3.0, X, 0.5, -0.5, "2.2.1"),              # washout turned the platform, longitudinal at speed
        (0.0, X, Y, math.pi / 2, "2.2.2"),         # longitudinal at standstill, wheels 90 deg off
        (0.05, math.pi, Y, -math.pi / 2, "2.2.2"),  # braking, creeping
    ],
)
def test_every_case(speed, demand, wheels, offset, case):
    c = classify_case(speed, demand, [wheels] * 3, offset)
    assert c.case == case
    assert c.description == CASE_DESCRIPTIONS[case]
    assert c.same_heading == case.startswith("1.")
    assert c.lateral == (case.startswith("1.1") or case.startswith("2.1"))


SEVEN = ("1.1.1", "1.1.2", "1.2", "2.1.1", "2.1.2", "2.2.1", "2.2.2")


def _by_definition(same, lateral, moving):
    """07-power-latency.md: (1) same heading: (1.1) lateral, (1.1.1) at speed, (1.1.2) near
    standstill; (1.2) longitudinal. (2) different heading: (2.1) lateral, (2.1.1) at speed,
    (2.1.2) near standstill; (2.2) longitudinal, "same as 2.1": (2.2.1) at speed, (2.2.2) near
    standstill."""
    if same:
        return ("1.1.1" if moving else "1.1.2") if lateral else "1.2"
    return ("2.1." if lateral else "2.2.") + ("1" if moving else "2")


def test_every_case_is_listed_with_the_worst_last():
    assert set(CASES) == set(CASE_DESCRIPTIONS) == set(SEVEN) and len(CASES) == 7
    assert CASES[-1] == "2.1.2"


def test_each_of_the_seven_cases_is_reached_by_its_definition():
    """A grid of states over speed (around the 0.1 m/s standstill limit), demand direction
    (around the 45 deg lateral/longitudinal limit), heading offset (around the 0.1 rad
    tolerance) and wheel angles: every state lands in the case its three attributes define,
    and each of the seven cases is reached."""
    seen = set()
    for speed in (0.0, 0.05, 0.099, 0.1, 0.5, 8.0):
        for demand in (0.0, 0.3, 0.7, 0.9, Y, 2.0, math.pi, -Y, -0.3):
            for offset in (0.0, 0.09, -0.09, 0.11, -0.5, math.pi / 2, math.pi, 2 * math.pi + 0.05):
                for wheels in ([0.0] * 3, [Y] * 3, [0.1, -0.4, 1.2]):
                    c = classify_case(speed, demand, wheels, offset)
                    same = abs((offset + math.pi) % (2 * math.pi) - math.pi) <= 0.1
                    lateral = abs(math.sin(demand)) > abs(math.cos(demand))
                    moving = speed >= 0.1
                    assert (c.same_heading, c.lateral, c.moving) == (same, lateral, moving)
                    assert c.case == _by_definition(same, lateral, moving), (speed, demand, offset, wheels)
                    seen.add(c.case)
    assert seen == set(SEVEN)


def test_the_speed_split_of_case_2_2_is_the_standstill_limit():
    # 2.2 splits like 2.1: at or above standstill_speed_mps it is 2.2.1, below 2.2.2
    assert classify_case(0.3, X, 0.0, 0.5).case == "2.2.1"
    assert classify_case(0.3, X, 0.0, 0.5, standstill_speed_mps=0.5).case == "2.2.2"
    assert classify_case(0.1, X, 0.0, 0.5).case == "2.2.1"  # the limit itself counts as moving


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
