# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Read pytest's junit xml and fail unless at least one test ran (and none failed).

Usage: python .ci/junit_summary.py build/railload_ros/pytest.xml [--label NAME]
                                   [--skip-reason TEXT]

colcon's pytest step treats pytest's exit code 5 ("no tests collected") as success, so
`make test` calls this after `colcon test` to make "no test ran" a failure.  The last line
it prints is a plain closing line: ``railload_ros: N passed, N failed, N skipped``
(``--label`` names another run).  With ``--skip-reason TEXT`` a test skipped for a reason
that does not contain TEXT fails the run: the skips expected are counted, no other can
hide a failure.
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main(argv: list[str]) -> int:
    """Print the totals of one junit xml file; return 0 only if tests ran and all passed."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('path', type=Path)
    parser.add_argument('--label', default='railload_ros')
    parser.add_argument('--skip-reason', default=None)
    args = parser.parse_args(argv[1:])
    path, label = args.path, args.label
    if not path.is_file():
        print(f'{label}: no test result at {path}: no test ran', file=sys.stderr)
        return 1
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        print(f'{label}: unreadable test result {path}: {error}', file=sys.stderr)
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
    unexpected = []
    if args.skip_reason is not None:
        unexpected = [f"{case.get('classname')}::{case.get('name')}: {skip.get('message')}"
                      for case in root.iter('testcase') for skip in case.findall('skipped')
                      if args.skip_reason not in (skip.get('message') or '')]
        for line in unexpected:
            print(f'{label}: skipped for another reason than "{args.skip_reason}": {line}')
    if missing:
        print(f'{label}: pytest did not write a result (it crashed or was not run)')
    elif passed <= 0 and failed == 0:
        print(f'{label}: no test ran (pytest collected nothing, or everything was '
              'skipped or deselected)')
    print(f'{label}: {passed} passed, {failed} failed, {skipped} skipped')
    return 0 if passed > 0 and failed == 0 and not missing and not unexpected else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv))
