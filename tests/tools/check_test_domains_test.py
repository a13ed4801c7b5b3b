#!/usr/bin/env python3
"""tools/check_test_domains.py on a saved `ctest --show-only=json-v1` of its own: each way a test
can be given a domain in 101..214 (a script's positional DOMAIN, --domain N, --domain=N,
--domain-base N, launch's --set domain=N) and one past 232 fails, naming the test and the domain;
usable domains (0..100, 215..232), other flags' values (--timeout 900) and bare numbers past 232
(a fuzzer's run count) pass.

  check_test_domains_test.py REPO
"""
import json
import os
import subprocess
import sys
import tempfile

repo = sys.argv[1]
checker = os.path.join(repo, "tools", "check_test_domains.py")
failures = []


def check(commands):
    """The checker's exit code and stderr for tests named after their index, with these argv tails."""
    tests = {"tests": [{"name": f"t{i}", "command": ["prog", *c]} for i, c in enumerate(commands)]}
    with tempfile.NamedTemporaryFile("w", suffix=".json", prefix=f"adaptarm_domains_{os.getpid()}_",
                                     delete=False) as f:
        json.dump(tests, f)
    try:
        r = subprocess.run([sys.executable, checker, "--tests-json", f.name], capture_output=True, text=True)
    finally:
        os.unlink(f.name)
    return r.returncode, r.stderr


def expect(condition, what, output=""):
    if not condition:
        failures.append(what)
        print(f"FAIL: {what}\n{output}", file=sys.stderr)


refused = [["script.sh", "/some/dir", "185"], ["--domain", "141"], ["--domain=120"], ["--domain-base", "143"],
           ["launch", "stack.yaml", "--set", "domain=200"], ["--domain", "233"]]
for command in refused:
    rc, err = check([command])
    domain = [a.rsplit("=", 1)[-1] for a in command if a.rsplit("=", 1)[-1].isdigit()][-1]
    expect(rc == 1 and f"t0: domain {domain} " in err, f"{command} refused naming t0 and domain {domain}", err)

accepted = [["script.sh", "53"], ["--domain", "100"], ["--domain", "215"], ["--domain=232"], ["script.sh", "0", "70"],
            ["--timeout", "900"], ["--timeout", "120"], ["--runs", "100000", "fuzz_cdr"], ["version.sh", "0.13.0"]]
rc, err = check(accepted)
expect(rc == 0, "usable domains and other numbers accepted", err)

if failures:
    sys.exit(1)
print("check_test_domains refuses every ephemeral-range domain of a test command, and nothing else: OK")
