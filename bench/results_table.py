#!/usr/bin/env python3
"""Tabulates or plots one figure of bench/results/ over its history, and checks the files.

    bench/results_table.py --case seed20k --threads 2 --particles 19440  # steps/s over time
    bench/results_table.py --case seed20k --figure bytes_per_particle
    bench/results_table.py --case seed20k --threads 2 --plot steps.png # the same as a plot
    bench/results_table.py --check                                     # every file's schema

--case matches runs whose case starts with it (a scene name: seed20k; labels of the old
sessions follow it in brackets); --exact matches the whole case. The schema is in
bench/results_schema.py."""
import argparse
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_schema import FIGURES, problems_of  # noqa: E402

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")


def load(folder):
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        with open(path, encoding="utf-8") as f:
            yield path, json.load(f)


def matching(folder, args):
    rows = []
    for path, doc in load(folder):
        for run in doc.get("runs", []):
            case = run.get("case", "")
            if args.case and not (case == args.case if args.exact else case.startswith(args.case)):
                continue
            if args.method and run.get("method") not in (args.method, None):
                continue
            if args.threads and run.get("threads") != args.threads:
                continue
            if args.particles and not (
                    isinstance(run.get("particles"), int)
                    and abs(run["particles"] - args.particles) <= 0.05 * args.particles):
                continue
            if args.figure not in run:
                continue
            rows.append((doc["date"], doc["commit"], doc["machine"], run, os.path.basename(path)))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--folder", default=HERE, help="the results folder (default: bench/results)")
    p.add_argument("--case", help="runs whose case starts with this")
    p.add_argument("--exact", action="store_true", help="--case must match the whole case")
    p.add_argument("--method", help="wcsph or dfsph")
    p.add_argument("--threads", type=int)
    p.add_argument("--particles", type=int, help="runs within 5 %% of this many fluid particles")
    p.add_argument("--figure", default="steps_per_s", choices=sorted(FIGURES))
    p.add_argument("--plot", metavar="FILE.png", help="plot the figure over the dates")
    p.add_argument("--check", action="store_true", help="check every file against the schema")
    p.add_argument("--self-test", action="store_true", help="the check finds a broken file")
    args = p.parse_args()

    if args.self_test:
        good = {"schema": "buoy-bench-results/1", "machine": "m", "cpu": "c", "commit": "abc",
                "date": "2026-12-24", "command": "build/buoy bench",
                "runs": [{"case": "seed20k", "threads": 2, "steps_per_s": 500.0}]}
        broken = dict(good, runs=[{"case": "seed20k", "threads": 2, "speed": 500.0}])
        del broken["cpu"]
        found = problems_of(broken)
        if problems_of(good) or sorted(found) != sorted(
                ["no 'cpu'", "runs[0]: unknown key 'speed'",
                 "runs[0]: no figure (one of " + ", ".join(FIGURES) + ")"]):
            print("self-test failed:", problems_of(good), found)
            return 1
        print("bench results self-test: a good file passes, a broken one is named")
        return 0

    if args.check:
        bad, files = 0, 0
        for path, doc in load(args.folder):
            files += 1
            for problem in problems_of(doc):
                print(f"{os.path.basename(path)}: {problem}")
                bad += 1
        if files == 0:
            print(f"no results in {args.folder}")
            return 1
        if bad == 0:
            print(f"bench results: all {files} files follow the schema")
        return 1 if bad else 0

    rows = matching(args.folder, args)
    if not rows:
        print("no run matches", file=sys.stderr)
        return 1
    print(f"| date | commit | machine | case | method | threads | SIMD | particles | {args.figure} |")
    print("|---|---|---|---|---|---|---|---|---|")
    for date, commit, machine, run, _ in rows:
        value = run[args.figure]
        print(f"| {date} | {commit[:40]} | {machine[:40]} | {run['case'][:70]} | "
              f"{run.get('method', '')} | {run.get('threads', '')} | {run.get('simd', '')} | "
              f"{run.get('particles', '')} | {value:.4g} |")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        import datetime

        dates = [datetime.date.fromisoformat(r[0][:10]) for r in rows]
        values = [r[3][args.figure] for r in rows]
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(dates, values, "o", alpha=0.6)
        ax.set_ylabel(FIGURES[args.figure])
        ax.set_title(f"{args.case or 'every case'}"
                     + (f", {args.threads} threads" if args.threads else ""))
        fig.autofmt_xdate()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print(f"plot: {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
