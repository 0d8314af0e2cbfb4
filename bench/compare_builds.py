#!/usr/bin/env python3
"""Compares buoy builds on this machine, paired round by round.

The project VM's speed drifts by up to a third within minutes, so two builds timed one after
the other in separate runs cannot be compared. This runs `buoy bench --json` for every build in
turn, round after round (short runs, so a round sees one state of the machine; each round
starts with the next build in turn), and reports for
each build the median over rounds of its steps/s and stage times divided by the first build's
in the same round, with the spread of those ratios.

    bench/compare_builds.py --build old=/tmp/buoy_old --build new=build/buoy \\
        --rounds 10 --threads 2 [--method dfsph] [--steps 60] [--pin 1] [--out runs.jsonl]

A build may be a wrapper script (to set environment variables, say). --pin runs each bench
under `taskset -c CORE` (single-thread runs: the VM's cores are not always equally fast).
"""
import argparse
import json
import statistics
import subprocess
import sys


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--build", action="append", required=True, metavar="NAME=PATH",
                   help="a build to compare (the first is the reference)")
    p.add_argument("--rounds", type=int, default=8)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--method", default="wcsph")
    p.add_argument("--scene", default="seed20k")
    p.add_argument("--steps", type=int, default=60, help="timed steps per run")
    p.add_argument("--warmup", type=int, help="untimed steps first (buoy bench's default: 50)")
    p.add_argument("--pin", type=int, help="run under taskset -c PIN")
    p.add_argument("--out", help="write every run's JSON here, one line each")
    args = p.parse_args()
    builds = []
    for b in args.build:
        name, sep, path = b.partition("=")
        if not sep or not name or not path:
            p.error(f"--build {b!r}: expected NAME=PATH")
        builds.append((name, path))
    if len(builds) < 2:
        p.error("give at least two builds")
    if args.rounds < 1:
        p.error(f"--rounds {args.rounds}: must be at least 1")
    return args, builds


def bench(path, args):
    cmd = [path, "bench", "--scene", args.scene, "--method", args.method, "--steps",
           str(args.steps), "--repeats", "1", "--threads", str(args.threads), "--json"]
    if args.warmup is not None:
        cmd += ["--warmup", str(args.warmup)]
    if args.pin is not None:
        cmd = ["taskset", "-c", str(args.pin)] + cmd
    try:
        run = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"{' '.join(cmd)}: {e.strerror}")
    if run.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {run.returncode}: {run.stderr.strip()}")
    return json.loads(run.stdout)


def main():
    args, builds = parse_args()
    out = open(args.out, "w") if args.out else None
    rounds = []
    for r in range(1, args.rounds + 1):
        results = {}
        # Each round starts with the next build: which runs first in a round moves the
        # figures by a few per cent on the project VM (measured: 0.934 one way round, 1.025
        # the other, for two builds of the same solver code).
        shift = (r - 1) % len(builds)
        for name, path in builds[shift:] + builds[:shift]:
            results[name] = bench(path, args)
            if out:
                out.write(json.dumps({"round": r, "build": name, "r": results[name]}) + "\n")
                out.flush()
        rounds.append(results)
        line = ", ".join(f"{n} {results[n]['steps_per_s']:.1f}" for n, _ in builds)
        # The machine check of each run (buoy bench on 2 threads or more, builds that have
        # it): the lowest says whether the vCPUs shared a core during the round.
        checks = [min(c["before"], c["after"]) for c in
                  (results[n].get("parallel_compute") for n, _ in builds) if c]
        check = f"; cores {min(checks):.2f}" if checks else ""
        # And the slowest hand-over of a cache line between two threads (builds that have it).
        handoffs = [max(c["before"], c["after"]) for c in
                    (results[n].get("cache_line_handoff_ns") for n, _ in builds) if c]
        if handoffs:
            check += f"; cache line {max(handoffs):.0f} ns"
        print(f"round {r}/{args.rounds}: steps/s {line}{check}", flush=True)
    ref = builds[0][0]
    print(f"\n{args.scene} {args.method}, {args.threads} thread(s), {args.steps} steps a run, "
          f"{args.rounds} rounds; ratios to {ref} in the same round (median, min ... max):")
    for name, _ in builds:
        sps = [x[name]["steps_per_s"] for x in rounds]
        print(f"  {name}: steps/s median {statistics.median(sps):.1f}, best {max(sps):.1f}")
        if name == ref:
            continue
        ratios = [x[name]["steps_per_s"] / x[ref]["steps_per_s"] for x in rounds]
        print(f"    steps/s ratio {statistics.median(ratios):.3f} "
              f"({min(ratios):.3f} ... {max(ratios):.3f})")
        for stage in rounds[0][ref]["ms_per_stage"]:
            pairs = [(x[name]["ms_per_stage"][stage], x[ref]["ms_per_stage"][stage])
                     for x in rounds]
            if any(b <= 0.0 for _, b in pairs):
                continue
            stage_ratios = [a / b for a, b in pairs]
            print(f"    {stage} time ratio {statistics.median(stage_ratios):.3f}")


if __name__ == "__main__":
    main()
