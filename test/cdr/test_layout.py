# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""cdr.layout: the stamp and the name count are peeked from the bytes rosbags serializes,
in either byte order, and a payload too short for them gives None."""

from __future__ import annotations

import pytest

from railload_ros.cdr.typestore import (
    fluid_pressure_msg,
    joint_state_msg,
    typestore,
    wrench_stamped_msg,
)
from railload_ros.cdr.layout import (
    FLUID_PRESSURE,
    is_plain_le,
    JOINT_STATE,
    layout_of,
    peek_name_count,
    peek_stamp,
    peek_stamp_ns,
    WRENCH_STAMPED,
)

STAMP_S = 1_717_200_003.25
STAMP = (1_717_200_003, 250_000_000)
MESSAGES = {
    JOINT_STATE: joint_state_msg(STAMP_S, ['a', 'bc', 'def'], [1.0, 2.0, 3.0], frame_id='f'),
    FLUID_PRESSURE: fluid_pressure_msg(STAMP_S, 3.5e6, frame_id='base_link'),
    WRENCH_STAMPED: wrench_stamped_msg(STAMP_S, 'wheel_a', (1.0, 2.0, 3.0)),
}


def serialized(msgtype: str, *, little_endian: bool = True) -> bytes:
    return bytes(typestore().serialize_cdr(MESSAGES[msgtype], msgtype,
                                           little_endian=little_endian))


@pytest.mark.parametrize('msgtype', list(MESSAGES))
@pytest.mark.parametrize('little_endian', [True, False])
def test_the_stamp_is_peeked_in_either_byte_order(msgtype, little_endian):
    raw = serialized(msgtype, little_endian=little_endian)
    assert is_plain_le(raw) == little_endian
    assert peek_stamp(raw) == STAMP
    assert peek_stamp_ns(raw) == STAMP[0] * 1_000_000_000 + STAMP[1]


@pytest.mark.parametrize('little_endian', [True, False])
def test_the_name_count_is_peeked(little_endian):
    assert peek_name_count(serialized(JOINT_STATE, little_endian=little_endian)) == 3


@pytest.mark.parametrize('raw', [b'', b'\x00\x01\x00\x00', b'\x00\x01\x00\x00\x01\x00'])
def test_too_short_a_payload_gives_none(raw):
    assert peek_stamp(raw) is None
    assert peek_stamp_ns(raw) is None
    assert peek_name_count(raw) is None


def test_nanoseconds_out_of_range_give_no_stamp():
    raw = bytearray(serialized(FLUID_PRESSURE))
    raw[8:12] = (1_000_000_000).to_bytes(4, 'little')
    assert peek_stamp(bytes(raw)) is None


@pytest.mark.parametrize('msgtype', list(MESSAGES))
def test_a_layout_is_found_for_little_endian_payloads_only(msgtype):
    layout = layout_of(msgtype, serialized(msgtype))
    assert layout is not None and layout.size <= len(serialized(msgtype)) <= layout.size + 3
    assert layout_of(msgtype, serialized(msgtype, little_endian=False)) is None
    if msgtype == JOINT_STATE:
        assert layout.names == ('a', 'bc', 'def')
        assert layout.fields['position'].count == 3 and layout.fields['effort'].count == 0
