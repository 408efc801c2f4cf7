# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Which bags an archive holds, where their results go, and when a result is reusable.

An archive is given as any mix of: a bag folder (a rosbag2 folder with ``metadata.yaml``),
a folder tree (every bag folder in it, not looking inside bags), a glob (``'shifts/*/*'``,
``**`` allowed) or a list file (one path per line, relative to the list file; ``#``
starts a comment).  Each bag's results are named by its path relative to the deepest
folder that holds all the bags, so an archive's tree reappears under the output folder.

:func:`content_key` decides whether a stored result belongs to a bag: a SHA-256 over the
bytes (and sizes and names) of every file of the bag, the bytes of the parameter file
and the analysis options.  Modification times are left out on purpose: an archive
copied to another disk is still done, and a bag rewritten with the same bytes is the
same bag.
"""

from __future__ import annotations

import glob
import hashlib
import os
from pathlib import Path
from typing import Iterable, NamedTuple

#: Bumped when the per-bag table or the summary rows change meaning (old results redone).
RESULT_FORMAT = 1
_GLOB_CHARS = frozenset('*?[')


class FleetInputError(ValueError):
    """An archive source that is neither a bag, a folder, a glob nor a list file."""


class BagSource(NamedTuple):
    """One bag of the archive."""

    path: Path
    """The bag folder (absolute)."""
    name: str
    """Its path relative to the archive's root folder (posix), e.g. ``m01/shift_02``."""


def is_bag(path: Path) -> bool:
    """Whether ``path`` is a rosbag2 folder."""
    return path.is_dir() and (path / 'metadata.yaml').is_file()


def _bags_in_tree(root: Path) -> list[Path]:
    found = []
    for folder, subfolders, _files in os.walk(root):
        here = Path(folder)
        if is_bag(here):
            found.append(here)
            subfolders.clear()  # a bag holds no bags
        else:
            subfolders.sort()
    return found


def _expand(source: str, *, base: Path, depth: int = 0) -> list[Path]:
    path = Path(source).expanduser()
    if not path.is_absolute():
        path = base / path
    if is_bag(path):
        return [path]
    if path.is_dir():
        return _bags_in_tree(path)
    if path.is_file():
        if depth > 0:
            raise FleetInputError(f"list file '{path}' names another list file")
        return _read_list(path)
    if _GLOB_CHARS & set(source):
        matches = sorted(glob.glob(str(path), recursive=True))
        bags = [bag for match in matches for bag in
                ([Path(match)] if is_bag(Path(match))
                 else _bags_in_tree(Path(match)) if Path(match).is_dir() else [])]
        if not bags:
            raise FleetInputError(f"the glob '{source}' matches no bag")
        return bags
    raise FleetInputError(f"'{source}' is no bag, folder, glob or list file")


def _read_list(path: Path) -> list[Path]:
    try:
        text = path.read_text(encoding='utf-8')
    except (OSError, UnicodeDecodeError) as error:
        raise FleetInputError(f"cannot read the list file '{path}': {error}") from None
    bags = []
    for line in text.splitlines():
        entry = line.split('#', 1)[0].strip()
        if entry:
            bags.extend(_expand(entry, base=path.parent, depth=1))
    return bags


def find_bags(sources: Iterable[str]) -> list[BagSource]:
    """The bags of an archive (module docstring), each once, in a stable order.

    Raises:
        FleetInputError: a source is none of the accepted kinds, or there is no bag.
    """
    paths: dict[Path, None] = {}
    for source in sources:
        for bag in _expand(str(source), base=Path.cwd()):
            paths.setdefault(bag.resolve(), None)
    if not paths:
        raise FleetInputError('no bag found in ' + ', '.join(map(str, sources)))
    bags = sorted(paths)
    root = (Path(os.path.commonpath([bag.parent for bag in bags])) if len(bags) > 1
            else bags[0].parent)
    return [BagSource(bag, bag.relative_to(root).as_posix()) for bag in bags]


def file_digest(path: Path) -> str:
    """SHA-256 of a file's bytes (read in blocks, so any size fits in memory)."""
    with path.open('rb') as stream:
        return hashlib.file_digest(stream, 'sha256').hexdigest()


def content_key(bag: Path, params_digest: str, options: str) -> str:
    """The key of one bag's result: its files' names, sizes and bytes, the parameter
    file's digest and the options (``causal=..``, ``namespace=..``).

    Raises:
        OSError: a file of the bag cannot be read.
    """
    digest = hashlib.sha256(f'railload-fleet/{RESULT_FORMAT}\n{params_digest}\n{options}\n'
                            .encode())
    for file in sorted(p for p in bag.rglob('*') if p.is_file()):
        relative = file.relative_to(bag).as_posix()
        digest.update(f'{relative}\n{file.stat().st_size}\n{file_digest(file)}\n'.encode())
    return digest.hexdigest()
