#!/usr/bin/env python3
"""README.md as a contract: every ```sh block runs, in order, as a user would type it.

All blocks run in one bash session (a `cd` or an `export` carries over, as in a terminal) in a
scratch directory holding a copy of the repository's config/ and tools/, `build` (a link to the
build tree) and the built executables on PATH (so `adaptarm ...` and `build/cli/adaptarm ...` both
work). Substituted: the domain (`--domain 7`, `domain=7`, `ADAPTARM_DOMAIN_ID=7` -> a domain of the
test's own, also exported as ADAPTARM_DOMAIN_ID) and the install prefix (`/opt/adaptarm` -> the
scratch directory's `prefix/`).

Conventions (docs for README writers; also in docs/readme-test.md):
  * A command line's comment after ` # ` may hold
      `→ TEXT`     an output line the program prints (stdout or stderr); `<...>` and `…` match
                   anything; several quotes are separated by ` · `;
      `(exit N)`   the exit code the README announces (otherwise it must be 0).
  * A line ending in `&` runs in the background; it is stopped with SIGINT (Ctrl-C) when its
    block ends, unless it ended by itself (then its exit code counts like any other).
  * A marker on the line before the fence says how the block is run elsewhere:
      <!-- readme-test: docker -->            needs docker (tests/deploy runs it)
      <!-- readme-test: two-hosts -->         needs two hosts (tests/netns runs the topology)
      <!-- readme-test: skip REASON -->       not run here, REASON says where it is tested
      <!-- readme-test: realtime -->          runs on the wall clock (a late command on a busy machine
                                             e-stops it): run only with --realtime, not in ctest
    Blocks other than ```sh (yaml, text) are not run.
The test fails on a non-zero exit the README does not announce, on a quoted line the program
no longer prints, and on a block that does not end within its time limit.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

MARKER = re.compile(r"<!--\s*readme-test:\s*([\w-]+)\s*(.*?)\s*-->")
ROUTED = {"docker", "two-hosts", "skip", "realtime"}


class Command:
    def __init__(self, section, line_no, text, comment):
        self.section, self.line_no, self.text = section, line_no, text
        self.background = text.endswith("&")
        m = re.search(r"\(exit (\d+)\)", comment)
        self.expected_rc = int(m.group(1)) if m else 0
        self.quotes = []
        if "→" in comment:
            quoted = comment.split("→", 1)[1]
            quoted = re.sub(r"\s*\(exit \d+\)\s*$", "", quoted)
            self.quotes = [q.strip() for q in quoted.split(" · ") if q.strip()]


class Block:
    def __init__(self, section, line_no, marker, reason):
        self.section, self.line_no, self.marker, self.reason = section, line_no, marker, reason
        self.commands = []


def split_comment(line):
    """`cmd  # comment` -> (cmd, comment); a # inside quotes or a word (a#b) is not a comment."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i].rstrip(), line[i + 1:].strip()
    return line.rstrip(), ""


def parse(readme):
    blocks, section, marker, reason = [], "", None, ""
    lines = open(readme, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("## "):
            section = line[3:].strip()
        m = MARKER.search(line)
        if m:
            marker, reason = m.group(1), m.group(2)
            if marker not in ROUTED:
                sys.exit(f"README.md:{i + 1}: unknown readme-test marker '{marker}' (known: {', '.join(sorted(ROUTED))})")
        elif line.startswith("```"):
            info = line[3:].strip()
            block = Block(section, i + 1, marker if info == "sh" else "not-sh", reason)
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                text, comment = split_comment(lines[i].strip())
                if text:
                    block.commands.append(Command(section, i + 1, text, comment))
                i += 1
            blocks.append(block)
            marker, reason = None, ""
        elif line.strip():
            marker, reason = None, ""  # a marker belongs to the fence right after it
        i += 1
    return blocks


def substitute(text, domain, prefix):
    text = re.sub(r"--domain 7\b", f"--domain {domain}", text)
    text = re.sub(r"\bdomain=7\b", f"domain={domain}", text)
    text = re.sub(r"\bADAPTARM_DOMAIN_ID=7\b", f"ADAPTARM_DOMAIN_ID={domain}", text)
    text = re.sub(r"\bdomain 7\b", f"domain {domain}", text)  # in quoted output
    return text.replace("/opt/adaptarm", prefix)


def quote_pattern(quote):
    """A quoted output line as a pattern: whitespace collapsed, `<...>` and `…` match anything."""
    pieces = re.split(r"<[^>]*>|…", " ".join(quote.split()))
    return re.compile(".*".join(re.escape(p) for p in pieces))


STOP_JOB = """
stop_job() {  # N: Ctrl-C to background command N if it still runs (as a user would), then reap it
  local pid; pid=$(cat out/$1.pid)
  if [ ! -e out/$1.rc ] && kill -0 "$pid" 2>/dev/null; then
    echo stopped > out/$1.stopped
    kill -INT -- "-$pid" 2>/dev/null
    for _ in $(seq 300); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$pid" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
  return 0
}
"""


def script_for(blocks, work, domain, prefix):
    """One bash session: command N's output to out/N.log, its exit code to out/N.rc."""
    s = ["set -m", STOP_JOB, f"cd {work}", "export ADAPTARM_DOMAIN_ID=" + str(domain)]
    n = 0
    for b, block in enumerate(blocks):
        if block.marker:
            continue
        s.append(f"date +%s.%N > out/block{b}.begin")
        background = []
        for c in block.commands:
            n += 1
            c.index = n
            cmd = substitute(c.text, domain, prefix)
            s.append(f"date +%s.%N > out/{n}.start")
            if c.background:  # the job writes its own exit code when it ends by itself
                s.append(f"{{ {cmd[:-1].rstrip()} ; echo $? > out/{n}.rc ; }} > out/{n}.log 2>&1 < /dev/null &")
                s.append(f"echo $! > out/{n}.pid")
                background.append(n)
            else:
                s.append(f"{{ {cmd} ; }} > out/{n}.log 2>&1 < /dev/null; echo $? > out/{n}.rc")
            s.append(f"date +%s.%N > out/{n}.end")
        s.extend(f"stop_job {k}" for k in background)
        s.append(f"date +%s.%N > out/block{b}.end")
    return "\n".join(s) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--readme", required=True)
    ap.add_argument("--source", required=True, help="repository root (config/, tools/ are copied)")
    ap.add_argument("--build", required=True, help="build tree (build/cli/adaptarm, ...)")
    ap.add_argument("--domain", type=int, default=46)
    ap.add_argument("--timeout", type=float, default=1200, help="for the whole README [s]")
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory")
    ap.add_argument("--list", action="store_true", help="print the blocks and commands, run nothing")
    ap.add_argument("--realtime", action="store_true", help="also run the blocks marked realtime (a quiet machine)")
    args = ap.parse_args()

    blocks = parse(args.readme)
    if args.realtime:
        for b in blocks:
            if b.marker == "realtime":
                b.marker = None
    if args.list:
        for b in blocks:
            print(f"[{b.section}] line {b.line_no}: {b.marker or 'run'} {b.reason}")
            for c in b.commands:
                print(f"    {'&' if c.background else ' '} {c.text}   exit={c.expected_rc} quotes={c.quotes}")
        return 0

    work = tempfile.mkdtemp(prefix="adaptarm-readme-")
    os.makedirs(f"{work}/out")
    for d in ("config", "tools", "examples"):
        shutil.copytree(f"{args.source}/{d}", f"{work}/{d}", symlinks=True)
    os.symlink(os.path.abspath(args.build), f"{work}/build")
    os.makedirs(f"{work}/bin")
    for exe in os.listdir(f"{args.build}/cli"):
        path = f"{args.build}/cli/{exe}"
        if exe.startswith("adaptarm") and os.access(path, os.X_OK) and os.path.isfile(path):
            os.symlink(os.path.abspath(path), f"{work}/bin/{exe}")
    env = dict(os.environ, PATH=f"{work}/bin:" + os.environ["PATH"])
    prefix = f"{work}/prefix"
    with open(f"{work}/readme.sh", "w") as f:
        f.write(script_for(blocks, work, args.domain, prefix))

    t0 = time.time()
    proc = subprocess.Popen(["bash", f"{work}/readme.sh"], cwd=work, env=env, start_new_session=True)
    try:
        proc.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    total = time.time() - t0

    def read(path):
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                return f.read()
        except FileNotFoundError:
            return None

    failures, ran, sections = [], 0, {}
    for b, block in enumerate(blocks):
        if block.marker:
            print(f"[{block.section}] README.md:{block.line_no}: not run here ({block.marker}{': ' + block.reason if block.reason else ''})")
            continue
        begin, end = read(f"{work}/out/block{b}.begin"), read(f"{work}/out/block{b}.end")
        if begin is not None and end is not None:
            sections[block.section] = sections.get(block.section, 0) + float(end) - float(begin)
        for c in block.commands:
            where = f"README.md:{c.line_no} [{c.section}] `{c.text}`"
            rc, log = read(f"{work}/out/{c.index}.rc"), read(f"{work}/out/{c.index}.log") or ""
            if read(f"{work}/out/{c.index}.start") is None:
                continue  # never reached: the block that hung is reported
            ran += 1
            stopped = read(f"{work}/out/{c.index}.stopped") is not None
            if rc is None:
                failures.append(f"{where}: did not end within the README's time limit ({args.timeout:.0f} s)\n{log[-3000:]}")
            elif not stopped and int(rc) != c.expected_rc:
                failures.append(f"{where}: exit {rc.strip()}, the README announces {c.expected_rc}\n{log[-3000:]}")
            lines = [" ".join(line.split()) for line in log.split("\n")]
            for q in c.quotes:
                pattern = quote_pattern(substitute(q, args.domain, prefix))
                if not any(pattern.search(line) for line in lines):
                    failures.append(f"{where}: the README quotes '{q}', which it no longer prints; it printed:\n{log[-3000:]}")
    print(f"\n{ran} commands of {sum(1 for b in blocks if not b.marker)} blocks run in {total:.1f} s "
          f"(scratch: {work}; domain {args.domain})")
    for name, secs in sections.items():
        print(f"  {secs:7.1f} s  {name}")
    if failures:
        print(f"\n{len(failures)} README contract failure(s):")
        for f in failures:
            print("FAIL: " + f)
    if not args.keep and not failures:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
