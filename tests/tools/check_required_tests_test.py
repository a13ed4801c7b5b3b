#!/usr/bin/env python3
"""tools/check_required_tests.py on a small ctest project of its own: a required test that is not
registered, one that skips (SKIP_RETURN_CODE), one that a -E left out of the run, and one that ran
and failed. --strict (CI) fails naming each of the first three; without it the same names are a
warning and the exit is 0; a list naming only tests that ran (failed or not) passes; gtest's
build-dependent parameter text is ignored; a name listed twice is refused.

  check_required_tests_test.py REPO
"""
import os
import subprocess
import sys
import tempfile
import textwrap

repo = sys.argv[1]
checker = os.path.join(repo, "tools", "check_required_tests.py")
failures = []


def expect(condition, what, output=""):
    if not condition:
        failures.append(what)
        print(f"FAIL: {what}\n{output}", file=sys.stderr)


with tempfile.TemporaryDirectory(prefix=f"adaptarm_required_tests_{os.getpid()}_") as work:
    # A project with no compiler (LANGUAGES NONE): configuring it takes a fraction of a second.
    with open(os.path.join(work, "CMakeLists.txt"), "w", encoding="utf-8") as f:
        f.write(textwrap.dedent("""\
            cmake_minimum_required(VERSION 3.19)
            project(required_tests_check LANGUAGES NONE)
            enable_testing()
            add_test(NAME passes COMMAND ${CMAKE_COMMAND} -E true)
            add_test(NAME fails COMMAND ${CMAKE_COMMAND} -E false)
            add_test(NAME skips COMMAND sh -c "exit 77")
            set_tests_properties(skips PROPERTIES SKIP_RETURN_CODE 77)
            add_test(NAME left_out COMMAND ${CMAKE_COMMAND} -E true)
            add_test(NAME "Suite/Case.Name/0  # GetParam() = 0x55d0c1a2b3c4 pointing to \\"x\\"" COMMAND ${CMAKE_COMMAND} -E true)
            """))
    build = os.path.join(work, "build")
    subprocess.run(["cmake", "-S", work, "-B", build], check=True, capture_output=True)
    junit = os.path.join(work, "junit.xml")
    subprocess.run(["ctest", "--test-dir", build, "-E", "left_out", "--output-junit", junit], capture_output=True)

    def check(names, *flags):
        listed = os.path.join(work, "required.txt")
        with open(listed, "w", encoding="utf-8") as f:
            f.write("# a comment line\n" + "".join(n + "\n" for n in names))
        r = subprocess.run([sys.executable, checker, build, listed, "--junit", junit, *flags],
                           capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr

    shrunk = ["passes", "fails", "skips", "left_out", "never_registered"]
    rc, out = check(shrunk, "--strict")
    expect(rc == 1, f"--strict on a shrunken suite: exit {rc}, expected 1", out)
    for line in ("  not registered: never_registered", "  skipped: skips", "  not run: left_out"):
        expect(line in out, f"--strict does not say '{line}'", out)
    expect("FAIL: the suite shrank" in out, "--strict does not say the suite shrank", out)
    for ran in ("passes", "fails"):
        expect(f": {ran}" not in out, f"'{ran}' ran, yet it is named", out)

    rc, out = check(shrunk)
    expect(rc == 0, f"a developer machine (no --strict): exit {rc}, expected 0", out)
    expect("  skipped: skips" in out and "  not run: left_out" in out and "never_registered" in out,
           "without --strict the shrinkage is not listed as a warning", out)

    rc, out = check(["fails", "passes", "Suite/Case.Name/0"], "--strict")
    expect(rc == 0, f"every required test ran (one failed: ctest's verdict): exit {rc}, expected 0", out)

    rc, out = check(["passes", "passes"], "--strict")
    expect(rc != 0 and "listed more than once: passes" in out, "a name listed twice is not refused", out)

print("check_required_tests: " + ("FAILED" if failures else "ok"))
sys.exit(1 if failures else 0)
