#!/usr/bin/env python3
"""Every `buoy` command line quoted in the README and in docs/ works: in fenced code blocks and
in `inline code`, each line that runs `buoy run`, `buoy bench` or `buoy view` (as `build/buoy`
or `buoy`, after `mpirun ...` or `taskset ...` too).

- A synopsis (a line with [optional] parts or placeholders such as SCENE.json) is checked
  against the subcommand's --help: every option it names must exist there.
- A concrete line is run, from a scratch folder, with the placeholders of PLACEHOLDERS filled
  in and made small: `run` for 0.02 simulated seconds, `bench` on 2,000 particles for a step,
  render sizes 64x48. `view` needs a display and is checked like a synopsis.

A misspelled option fails either way (`--help` alone would not catch it: the parser answers
help before it reads the rest).

Usage: check_commands.py BUOY-EXECUTABLE REPOSITORY-ROOT     check_commands.py --self-test"""
import os
import re
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_links import documents  # noqa: E402  (the README and every page under docs/)

INVOCATION = re.compile(r"(?:^|[\s`;])((?:build/)?buoy\s+(?:run|bench|view)\b.*)$")
INLINE = re.compile(r"`([^`]+)`")

# The placeholders the docs write, and what the check puts in their place.
PLACEHOLDERS = {
    "SCENE.json": "tests/scenes/small_dam.json",
    "SCENE": "tests/scenes/small_dam.json",
    "SECONDS": "0.02",
    "DIR": "out/doc_check",
    "FILE.mp4": "out/doc_check.mp4",
    "N": "1",
    "WHICH": "scalar",
    "WxH": "64x48",
    "VIEW": "full",
    "YAW,PITCH[,DIST]": "30,20",
    "$scene": "seed20k",
}
SYNOPSIS = re.compile(r"\[|\||\b(?:SCENE|SECONDS|DIR|WHICH|WxH|VIEW|YAW)\b|\.\.\.|…")


def quoted_lines(path):
    """(line number, command) for each buoy invocation quoted in the file."""
    fenced = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            pieces = [line] if fenced else INLINE.findall(line)
            for piece in pieces:
                piece = piece.split(" #")[0].strip()  # a shell comment
                piece = re.sub(r";\s*done.*$", "", piece)
                m = INVOCATION.search(piece)
                if m:
                    yield number, m.group(1).strip()


def options_of(buoy, sub, cache={}):
    if sub not in cache:
        text = subprocess.run([buoy, sub, "--help"], capture_output=True, text=True).stdout
        cache[sub] = set(re.findall(r"(--[a-z][a-z0-9-]*)", text))
    return cache[sub]


def small(sub, args):
    """The arguments of a concrete line made quick to run."""
    out, skip = [], False
    for k, a in enumerate(args):
        if skip:
            skip = False
            continue
        a = PLACEHOLDERS.get(a, a)
        if re.fullmatch(r"\d+x\d+", a):
            a = "64x48"
        if a in ("--duration", "--particles", "--steps", "--repeats", "--warmup") and k + 1 < len(args):
            skip = True  # set below
            continue
        out.append(a)
    if sub == "run":
        out += ["--duration", "0.02", "--quiet"]
    if sub == "bench":
        out += ["--particles", "2000", "--steps", "1", "--repeats", "1", "--warmup", "0", "--quiet"]
    return out


def check(buoy, root):
    problems, ran, checked = [], 0, 0
    seen = set()
    with tempfile.TemporaryDirectory() as scratch:
        os.symlink(os.path.join(root, "scenes"), os.path.join(scratch, "scenes"))
        os.makedirs(os.path.join(scratch, "tests"))
        os.symlink(os.path.join(root, "tests", "scenes"), os.path.join(scratch, "tests", "scenes"))
        for doc in documents(root):
            for number, line in quoted_lines(doc):
                where = f"{os.path.relpath(doc, root)}:{number}: {line}"
                if line in seen:
                    continue
                seen.add(line)
                words = shlex.split(line.replace("…", "..."))
                sub, args = words[1], words[2:]
                known = options_of(buoy, sub)
                for option in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", line):
                    if option not in known:
                        problems.append(f"{where}: {sub} has no option {option}")
                checked += 1
                if SYNOPSIS.search(" ".join(a for a in args if a not in PLACEHOLDERS)) or sub == "view":
                    continue
                # A mention of `buoy run` with no scene names the command, not a run.
                if "--help" in args or (sub == "run" and not any(a.endswith(".json") for a in args)):
                    continue
                command = [buoy, sub] + small(sub, args)
                done = subprocess.run(command, cwd=scratch, capture_output=True, text=True,
                                      timeout=300)
                ran += 1
                if done.returncode != 0:
                    tail = (done.stderr or done.stdout).strip().splitlines()[-1:]
                    problems.append(f"{where}: exit {done.returncode}: {' '.join(tail)}")
    return problems, checked, ran


def self_test():
    """The check finds a misspelled option in a synopsis and a failing concrete line."""
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "scenes"))
        os.makedirs(os.path.join(root, "tests", "scenes"))
        fake = os.path.join(root, "buoy")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\n"
                    "case \"$2\" in --help) echo '  --duration FLOAT  --out TEXT'; exit 0;; esac\n"
                    "for a in \"$@\"; do [ \"$a\" = missing.json ] && exit 2; done; exit 0\n")
        os.chmod(fake, 0o755)
        with open(os.path.join(root, "README.md"), "w") as f:
            f.write("```sh\nbuild/buoy run SCENE.json [--duraton SECONDS]\n```\n"
                    "Run `build/buoy run missing.json --out x`.\n"
                    "And `buoy run scenes/a.json --out y` works.\n")
        problems, checked, ran = check(fake, root)
        expected = ["README.md:2: build/buoy run SCENE.json [--duraton SECONDS]: run has no "
                    "option --duraton",
                    "README.md:4: build/buoy run missing.json --out x: exit 2: "]
        got = [p.rstrip() for p in problems]
        if got != [e.rstrip() for e in expected] or checked != 3 or ran != 2:
            print("self-test failed:", got, checked, ran)
            return 1
    print("commands self-test: finds a misspelled option and a failing line")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 3:
        print(__doc__)
        return 2
    buoy, root = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    problems, checked, ran = check(buoy, root)
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"commands: {checked} buoy command lines in README.md and docs/ checked, {ran} run")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
