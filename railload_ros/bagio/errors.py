# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The one exception type of bagio: every failure to open, read or write a bag."""

from __future__ import annotations

from os import PathLike

#: Longest reason text kept in a message, so that a message stays one readable line.
_MAX_REASON = 300


def one_line(text: object) -> str:
    """Collapse a text (or an exception) to one line of bounded length.

    Args:
        text: Any object; exceptions without a message give their type name.

    Returns:
        The text with all whitespace runs replaced by single spaces.

    """
    line = ' '.join(str(text).split())
    if not line and isinstance(text, BaseException):
        line = type(text).__name__
    if len(line) > _MAX_REASON:
        line = line[:_MAX_REASON - 3] + '...'
    return line


class BagError(Exception):
    """A bag cannot be opened, read or written; ``str(err)`` is one human-readable line.

    Examples of messages::

        bag 'x': no such rosbag2 folder
        bag 'x' is corrupt or truncated: File end magic is invalid.
        bag 'x' lacks the topics strokes, pressure/boom_head
        bag 'x': unknown message type foo/msg/Bar on /strokes

    """

    def __init__(self, message: str) -> None:
        """Initialize with a message, which is collapsed to one line."""
        super().__init__(one_line(message))

    @classmethod
    def about(cls, path: str | PathLike[str], what: str) -> BagError:
        """Make the error ``bag '<path>': <what>``."""
        return cls(f"bag '{path}': {what}")

    @classmethod
    def corrupt(cls, path: str | PathLike[str], reason: object) -> BagError:
        """Make the error ``bag '<path>' is corrupt or truncated: <reason>``."""
        return cls(f"bag '{path}' is corrupt or truncated: {one_line(reason)}")
