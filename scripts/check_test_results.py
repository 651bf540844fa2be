#!/usr/bin/env python3
"""Fails unless catkin's JUnit results exist, at least one test ran, and none failed.

catkin_test_results alone passes an empty folder, so a build that silently drops every
test would look green; this check does not.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def summarize(result_dir: Path):
    totals = {"tests": 0, "failures": 0, "errors": 0}
    bad = []
    for xml in sorted(result_dir.rglob("*.xml")):
        try:
            root = ET.parse(xml).getroot()
        except ET.ParseError as err:
            bad.append(f"{xml}: unreadable ({err})")
            continue
        suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
        for suite in suites:
            counts = {k: int(suite.get(k, 0)) for k in totals}
            for k in totals:
                totals[k] += counts[k]
            if counts["failures"] or counts["errors"]:
                bad.append(f"{xml.name}: {counts['failures']} failures, {counts['errors']} errors")
    return totals, bad


def main():
    result_dir = Path(sys.argv[1])
    if not result_dir.is_dir():
        print(f"check_test_results: no results in {result_dir}", file=sys.stderr)
        return 1
    totals, bad = summarize(result_dir)
    print(f"catkin tests: {totals['tests']} run, {totals['failures']} failures, {totals['errors']} errors")
    for line in bad:
        print("  FAILED " + line)
    if totals["tests"] == 0:
        print("check_test_results: no test ran", file=sys.stderr)
        return 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
