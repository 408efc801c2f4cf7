# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Read pytest's junit xml and fail unless at least one test ran (and none failed).

Usage: python .ci/junit_summary.py build/railload_ros/pytest.xml

colcon's pytest step treats pytest's exit code 5 ("no tests collected") as success, so
`make test` calls this after `colcon test` to make "no test ran" a failure.  The last line
it prints is a plain closing line: ``railload_ros: N passed, N failed, N skipped``.
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main(argv: list[str]) -> int:
    """Print the totals of one junit xml file; return 0 only if tests ran and all passed."""
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = Path(argv[1])
    if not path.is_file():
        print(f'railload_ros: no test result at {path}: no test ran', file=sys.stderr)
        return 1
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        print(f'railload_ros: unreadable test result {path}: {error}', file=sys.stderr)
        return 1
    suites = [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))
    totals = {'tests': 0, 'failures': 0, 'errors': 0, 'skipped': 0}
    for suite in suites:
        for key in totals:
            totals[key] += int(suite.get(key, 0))
    failed = totals['failures'] + totals['errors']
    skipped = totals['skipped']
    passed = totals['tests'] - failed - skipped
    missing = any(case.get('name') == 'pytest.missing_result' for case in root.iter('testcase'))
    if missing:
        print('railload_ros: pytest did not write a result (it crashed or was not run)')
    elif passed <= 0 and failed == 0:
        print('railload_ros: no test ran (pytest collected nothing, or everything was '
              'skipped or deselected)')
    print(f'railload_ros: {passed} passed, {failed} failed, {skipped} skipped')
    return 0 if passed > 0 and failed == 0 and not missing else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv))
