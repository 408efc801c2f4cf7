# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The licence header of every Python file, as ament_copyright reads it: added, or checked.

    python tools/license_headers.py           # add the header where it is missing
    python tools/license_headers.py --check   # list the files without it; exit 1 if any

The header is a copyright line and the SPDX identifier of package.xml's licence, above
the module docstring (below a ``#!`` line).  The files are those git knows (tracked, or
untracked and not ignored); a file that has a copyright line already is left as it is.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HOLDER = "railload_ros developers"
YEAR = 2026


def package_license(root: Path = ROOT) -> str:
    """The licence of package.xml (an SPDX identifier, e.g. ``Apache-2.0``)."""
    found = re.search(r"<license>\s*([^<\s]+)\s*</license>", (root / "package.xml").read_text())
    if found is None:
        raise SystemExit("package.xml names no licence")
    return found.group(1)


def header(license_id: str) -> str:
    """The two header lines, newline-terminated."""
    return f"# Copyright {YEAR} {HOLDER}\n# SPDX-License-Identifier: {license_id}\n"


def has_header(text: str, license_id: str) -> bool:
    """Whether the file's first comment lines hold a copyright line and the SPDX line."""
    top = text.split("\n", 4)[:4]
    return (any(re.match(r"# Copyright \d{4} ", line) for line in top)
            and f"# SPDX-License-Identifier: {license_id}" in top)


def with_header(text: str, license_id: str) -> str:
    """The text with the header inserted at the top (below a ``#!`` line)."""
    if text.startswith("#!"):
        first, _, rest = text.partition("\n")
        return f"{first}\n{header(license_id)}{rest}"
    return header(license_id) + text


def python_files(root: Path = ROOT) -> list[Path]:
    """Every .py file git knows in ``root`` (tracked, or untracked and not ignored)."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z", "--", "*.py"],
        cwd=root, check=True, capture_output=True).stdout.decode().split("\0")
    return sorted(root / name for name in listed if name and (root / name).is_file())


def missing(files: list[Path], license_id: str) -> list[Path]:
    """The files among ``files`` without the header."""
    return [path for path in files
            if not has_header(path.read_text(encoding="utf-8"), license_id)]


def main(argv: list[str] | None = None) -> int:
    """Add the missing headers, or with ``--check`` list the files without one."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only list, exit 1 if any")
    args = parser.parse_args(argv)
    license_id = package_license()
    without = missing(python_files(), license_id)
    for path in without:
        if args.check:
            print(f"{path.relative_to(ROOT)}: no licence header")
        else:
            text = path.read_text(encoding="utf-8")
            path.write_text(with_header(text, license_id), encoding="utf-8")
    if not args.check:
        print(f"license_headers: added to {len(without)} files")
    return 1 if args.check and without else 0


if __name__ == "__main__":
    sys.exit(main())
