# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Many messages of one topic serialized at once (:mod:`railload_ros.cdr.encode`), with
their bag times: what ``BagWriter.write_batches`` interleaves into a bag."""

from __future__ import annotations

from typing import Any, NamedTuple, TYPE_CHECKING

import numpy as np

from railload_ros.cdr.typestore import IMU, imu_msg, stamp_ns, typestore
from ..cdr.encode import encode_fluid_pressures, encode_joint_states, encode_wrenches

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike


class Batch(NamedTuple):
    """Serialized messages of one topic, ready for ``BagWriter.write_batches``."""

    topic: str
    timestamps_ns: np.ndarray
    """Bag (receive) times, int64 ns, shape (K,)."""
    payloads: Sequence[bytes]
    """CDR payloads, K of them."""


def _batch(topic: str, stamps_s: ArrayLike, recv_ns: ArrayLike | None,
           payloads: Sequence[bytes]) -> Batch:
    """The batch; bag times ``recv_ns`` (ns, shape (K,)), the header stamps if None."""
    if recv_ns is None:
        times = stamp_ns(np.asarray(stamps_s, dtype=np.float64).reshape(-1))
    else:
        times = np.asarray(recv_ns, dtype=np.int64).reshape(-1)
    return Batch(topic, times, payloads)


# Each takes the topic, the header stamps (s, shape (K,)), the arguments of its encoder
# in railload_ros.cdr.encode and ``recv_ns``, the bag times (ns, shape (K,); the header
# stamps if None).

def fluid_pressure_batch(topic: str, stamps_s: ArrayLike, *args: Any,
                         recv_ns: ArrayLike | None = None, **kwargs: Any) -> Batch:
    """A batch of FluidPressure messages (arguments as ``encode_fluid_pressures``)."""
    return _batch(topic, stamps_s, recv_ns, encode_fluid_pressures(stamps_s, *args, **kwargs))


def joint_state_batch(topic: str, stamps_s: ArrayLike, *args: Any,
                      recv_ns: ArrayLike | None = None, **kwargs: Any) -> Batch:
    """A batch of JointState messages with the same names (as ``encode_joint_states``)."""
    return _batch(topic, stamps_s, recv_ns, encode_joint_states(stamps_s, *args, **kwargs))


def wrench_batch(topic: str, stamps_s: ArrayLike, *args: Any,
                 recv_ns: ArrayLike | None = None, **kwargs: Any) -> Batch:
    """A batch of WrenchStamped messages of one frame (as ``encode_wrenches``)."""
    return _batch(topic, stamps_s, recv_ns, encode_wrenches(stamps_s, *args, **kwargs))


def imu_batch(topic: str, stamps_s: ArrayLike, accel: ArrayLike, rate: ArrayLike, *,
              recv_ns: ArrayLike | None = None) -> Batch:
    """A batch of Imu messages ((K, 3) specific force and rate), serialized one by one
    by rosbags (an IMU's 100 Hz needs no bulk encoder)."""
    store = typestore()
    stamps = np.asarray(stamps_s, dtype=np.float64).reshape(-1)
    payloads = [bytes(store.serialize_cdr(imu_msg(float(t), a, w), IMU))
                for t, a, w in zip(stamps, np.asarray(accel), np.asarray(rate))]
    return _batch(topic, stamps, recv_ns, payloads)
