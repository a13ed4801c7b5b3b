#!/usr/bin/env python3
"""The suite did not shrink: every test of tests/required_tests.txt is registered in the build
(`ctest --show-only=json-v1`) and, in the ctest run's JUnit file, ran: it is there (a run with
-R/-E that left it out did not run it) and was not skipped or disabled.

  tools/check_required_tests.py BUILD_DIR REQUIRED_LIST [--junit FILE] [--strict]
  tools/check_required_tests.py BUILD_DIR REQUIRED_LIST --print-registered   (the list's lines)

A test goes missing when its tool is absent at configure time (node/npm, clang's libFuzzer,
dpkg-deb, ...) and is skipped when it exits with its SKIP_RETURN_CODE (77: no root for network
namespaces, no docker daemon, ...). --strict (CI, ADAPTARM_FULL_SUITE=1): either fails (exit 1).
Without it (a developer machine): the same names are printed as a warning and the exit is 0.
Tests that ran and failed are ctest's verdict, not this one's. Tests registered but not listed
are fine (a new test joins the list when its author says it must run in CI).
"""
import argparse
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET


def normalised(name):
    """A test's name without what changes from build to build: gtest's "  # GetParam() = ..."
    suffix, and the addresses it prints for const char* parameters ("0x55… pointing to ")."""
    name = name.split("  # GetParam() = ", 1)[0]
    return re.sub(r"0x[0-9a-f]+ pointing to ", "", name)


def read_required(path):
    names = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            name = line.rstrip("\n")
            if name.strip() and not name.lstrip().startswith("#"):
                names.append(normalised(name.strip()))
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        sys.exit(f"check_required_tests: {path}: listed more than once: {', '.join(duplicates)}")
    return names


def registered_tests(build_dir):
    out = subprocess.run(["ctest", "--test-dir", build_dir, "--show-only=json-v1"], check=True,
                         capture_output=True, text=True).stdout
    return {normalised(t["name"]) for t in json.loads(out).get("tests", [])}


def junit_cases(junit):
    return list(ET.parse(junit).getroot().iter("testcase"))


def skipped_tests(cases):
    """Names whose JUnit status is neither run nor fail (ctest writes notrun or disabled)."""
    skipped = {}
    for case in cases:
        status = case.get("status", "run")
        if status in ("run", "fail"):
            continue
        reason = case.find("skipped")
        message = reason.get("message", "") if reason is not None else ""
        skipped[normalised(case.get("name"))] = f"{status}{': ' + message if message else ''}"
    return skipped


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("build_dir")
    p.add_argument("required_list")
    p.add_argument("--junit", help="the ctest run's --output-junit file (skips are checked in it)")
    p.add_argument("--strict", action="store_true", help="a missing or skipped required test fails (CI)")
    p.add_argument("--print-registered", action="store_true",
                   help="print the build's test names as the list holds them (sorted, normalised) and exit")
    a = p.parse_args()
    if a.print_registered:
        print(*sorted(registered_tests(a.build_dir)), sep="\n")
        return 0

    required = read_required(a.required_list)
    registered = registered_tests(a.build_dir)
    missing = [n for n in required if n not in registered]
    cases = junit_cases(a.junit) if a.junit else []
    skipped = skipped_tests(cases)
    skipped_required = [(n, skipped[n]) for n in required if n in skipped]
    # Registered but absent from the run's results: the run was narrowed (ctest -R/-E) past it.
    ran = {normalised(c.get("name")) for c in cases}
    not_run = [n for n in required if a.junit and n in registered and n not in ran]

    print(f"check_required_tests: {len(required)} required, {len(registered)} registered, "
          f"{len(missing)} required not registered, {len(skipped_required)} required skipped"
          + (f", {len(not_run)} required not run" if a.junit else ""))
    for n in missing:
        print(f"  not registered: {n}")
    for n, why in skipped_required:
        print(f"  skipped: {n} ({why})")
    shown = 20  # a developer's `tools/test.sh -R one_test` leaves out hundreds
    for n in not_run[:shown]:
        print(f"  not run: {n} (registered, but not in {a.junit})")
    if len(not_run) > shown:
        print(f"  not run: ... and {len(not_run) - shown} more")
    if not missing and not skipped_required and not not_run:
        return 0
    if a.strict:
        print("check_required_tests: FAIL: the suite shrank (a tool missing at configure time, a test skipping "
              "or left out of the run: install what tools/setup.sh lists, run as root, run ctest without -R/-E; "
              f"a renamed test: change its line in {a.required_list})")
        return 1
    print("check_required_tests: a developer machine may skip these (CI may not: ADAPTARM_FULL_SUITE=1)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
