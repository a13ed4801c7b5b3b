#!/usr/bin/env python3
"""No registered test is given a DDS domain whose UDP ports lie in Linux's ephemeral range.

  tools/check_test_domains.py BUILD_DIR             (the tests of `ctest --show-only=json-v1`)
  tools/check_test_domains.py --tests-json FILE     (that output, saved: the check's own test)

Both vendors put domain d on UDP ports 7400 + 250*d + {0, 1, 10 + 2p, 11 + 2p} (the RTPS default
mapping, p = participant index). For d in 101..214 these lie in 32768..60999, Linux's default
ip_local_port_range, where any other socket on the machine (another test's, docker's, apt's) may
already hold one; past 232 they pass 65535. Tests use 0..100 and 215..232 (docs/testing.md
"DDS domains", where the table of who uses which lives).

A domain on a test's command line is the value of --domain / --domain-base (also --domain=N) or
of domain=N (`launch --set domain=N`), each held to 0..100 and 215..232; or a bare integer
argument (a script's positional DOMAIN), refused in 101..214 (a bare integer past 232 is no
domain). A number that is no domain and falls in 101..214 goes after a flag (--timeout 120).
Domains inside a C++ test are held to the same rule at run time (tests/support/test_domain.hpp).
"""
import argparse
import json
import re
import subprocess
import sys

DOMAIN_FLAGS = ("--domain", "--domain-base")
DOMAIN_ASSIGNMENT = r"(--domain|--domain-base|(.*\b)?domain)=\d+"  # --domain=N, domain=N


def usable(domain):
    return 0 <= domain <= 100 or 215 <= domain <= 232


def in_ephemeral_band(domain):
    return 101 <= domain <= 214


def bad_domains(command):
    """(argument, domain) of each domain on `command` (argv) that a test must not use."""
    bad = []
    args = command[1:]
    i = 0
    while i < len(args):
        arg = args[i]
        value = None
        strict = True
        if arg in DOMAIN_FLAGS and i + 1 < len(args):
            value, shown = args[i + 1], f"{arg} {args[i + 1]}"
            i += 1
        elif re.fullmatch(DOMAIN_ASSIGNMENT, arg):
            value, shown = arg.rsplit("=", 1)[1], arg
        elif arg.startswith("-"):
            if "=" not in arg and i + 1 < len(args) and not args[i + 1].startswith("-"):
                i += 1  # the flag's value: not a positional argument, but maybe `--set domain=N`
                if re.fullmatch(DOMAIN_ASSIGNMENT, args[i]):
                    value, shown = args[i].rsplit("=", 1)[1], f"{arg} {args[i]}"
        elif re.fullmatch(r"\d+", arg):
            value, shown, strict = arg, arg, False
        i += 1
        if value is None or not re.fullmatch(r"\d+", value):
            continue
        domain = int(value)
        if (strict and not usable(domain)) or (not strict and in_ephemeral_band(domain)):
            bad.append((shown, domain))
    return bad


def registered_commands(build_dir):
    out = subprocess.run(["ctest", "--test-dir", build_dir, "--show-only=json-v1"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("build_dir", nargs="?")
    parser.add_argument("--tests-json", help="ctest --show-only=json-v1 output instead of running ctest")
    args = parser.parse_args()
    if bool(args.build_dir) == bool(args.tests_json):
        parser.error("give BUILD_DIR or --tests-json FILE")
    if args.tests_json:
        with open(args.tests_json, encoding="utf-8") as f:
            tests = json.load(f)
    else:
        tests = registered_commands(args.build_dir)
    failures = []
    count = 0
    for test in tests.get("tests", []):
        for shown, domain in bad_domains(test.get("command", [])):
            where = ("in Linux's ephemeral range 32768-60999" if in_ephemeral_band(domain) else "past 65535")
            failures.append(f"{test['name']}: domain {domain} ({shown}): its UDP ports from {7400 + 250 * domain} "
                            f"are {where}; use 0..100 or 215..232 (docs/testing.md \"DDS domains\")")
        count += 1
    for line in failures:
        print(f"check_test_domains: {line}", file=sys.stderr)
    if failures:
        return 1
    print(f"check_test_domains: {count} registered tests, no domain in 101..214 or past 232")
    return 0


if __name__ == "__main__":
    sys.exit(main())
