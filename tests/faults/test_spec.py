"""Faults as data: constructors validate, and text round-trips through parse_fault."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.errors import InputError
from sas.faults import (
    Fault,
    FaultKind,
    arm_disabled,
    fault_str,
    object_dropped,
    object_moved,
    object_removed,
    parse_fault,
    unreachable,
)

times = st.floats(0.0, 1e4, allow_nan=False)
coordinates = st.floats(-10.0, 10.0, allow_nan=False)
names = st.sampled_from(["tomato", "oil", "left", "right", "o1"])

faults = st.one_of(
    st.builds(object_moved, names, times, st.tuples(coordinates, coordinates, coordinates)),
    st.builds(object_dropped, names, times),
    st.builds(arm_disabled, names, times),
    st.builds(unreachable, names),
    st.builds(object_removed, names, times),
)


@given(faults)
def test_every_fault_reads_back_from_its_text(fault: Fault) -> None:
    assert parse_fault(fault_str(fault)) == fault
    assert fault_str(fault).startswith(fault.kind.value + "(")


def test_faults_are_written_by_name_and_time() -> None:
    assert parse_fault("arm_disabled(left, 4)") == arm_disabled("left", 4.0)
    moved = parse_fault(" object_moved( tomato , 2.5, 0.45, 0.3, 0.75 ) ")
    assert moved.kind is FaultKind.OBJECT_MOVED
    assert moved == object_moved("tomato", 2.5, (0.45, 0.3, 0.75))
    assert parse_fault("unreachable(oil)").at_s == 0.0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("explode(tomato, 1)", "unknown fault 'explode'"),
        ("arm_disabled(left)", r"takes 2 argument\(s\): arm_disabled\(ARM, AT_S\)"),
        ("arm_disabled(left, soon)", "must be numbers"),
        ("object_dropped(tomato, -1)", "finite number of seconds >= 0"),
        ("object_dropped(tomato, nan)", "finite number of seconds >= 0"),
        ("object_moved(tomato, 1, 0, 0, inf)", "finite position"),
        ("object_removed(Tomato, 1)", "must be a name"),
        ("arm_disabled left 4", "not a fault"),
    ],
)
def test_malformed_faults_say_what_is_expected(text: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        parse_fault(text)
