#!/usr/bin/env python3
"""Prints what the named tests wrote, from ctest's JUnit file, passed or not: the whole-stack
tests' figures (compose pairings' state counts and times, netns drop counts) reach the CI log
this way, not only on failure. A test the file does not have is named as absent.

  tools/print_test_output.py JUNIT_FILE TEST [TEST...]
"""
import sys
import xml.etree.ElementTree as ET


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    cases = {tc.get("name"): tc for tc in ET.parse(sys.argv[1]).iter("testcase")}
    for name in sys.argv[2:]:
        tc = cases.get(name)
        if tc is None:
            print(f"==== {name}: not in {sys.argv[1]}")
            continue
        out = tc.find("system-out")
        print(f"==== {name}: {tc.get('status')}, {float(tc.get('time', 0)):.0f} s")
        print((out.text or "").rstrip() if out is not None else "(no output)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
