#!/usr/bin/env python3
"""The Python module's cost on the design's 20,000-particle dam break (seed20k), against the
C++ command's `buoy bench` on the same scene, threads and build, rounds taking turns.

  - Python's World.advance against `buoy bench` (steps/s, medians over the rounds);
  - in Python, taking views of all nine arrays and summing each once after every step,
    against the steps alone (the views' and sums' share of a step).

    PYTHONPATH=build/python python3 bench/python_overhead.py --buoy build/buoy [--threads 2]
        [--rounds 5] [--steps 200]
Prints one JSON object.
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import tempfile
import time

import numpy as np

import buoy

ARRAYS = ["x", "y", "z", "vx", "vy", "vz", "density", "pressure", "ids"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--buoy", required=True, help="the buoy command of the same build")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--warmup", type=int, default=50)
    args = p.parse_args()

    scene = json.loads(buoy.builtin_scene("seed20k"))
    scene["output"]["loads"] = False  # as buoy bench times it: the solver alone
    dt = scene["solver"]["time_step"]["fixed"]
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(scene, f)
        scene_file = f.name

    def cpp_round():
        out = subprocess.run([args.buoy, "bench", "--scene", scene_file, "--threads",
                              str(args.threads), "--steps", str(args.steps), "--warmup",
                              str(args.warmup), "--repeats", "1", "--json", "--quiet"],
                             check=True, capture_output=True, text=True).stdout
        return json.loads(out)["steps_per_s"]

    def python_world():
        w = buoy.World(scene, threads=args.threads)
        w.advance(args.warmup * dt)
        return w

    def python_advance_round():
        w = python_world()
        s0, t0 = w.stats["steps"], time.perf_counter()
        w.advance(args.steps * dt)
        return (w.stats["steps"] - s0) / (time.perf_counter() - t0)

    def python_views_round():
        # Steps with and without the views and sums after them are drawn at random (the same
        # draw every round), so that both see the same stretch of the run (a dam break's steps
        # cost more as it spreads) and the VM's neighbours alike. What the sums leave behind
        # for the next step (the caches) counts as theirs: a step's time goes to what came
        # after the step before it.
        w = python_world()
        draw = random.Random(1)
        step_after = {False: [], True: []}
        sums = []
        total = 0.0
        viewed_before = False
        for _ in range(2 * args.steps):
            t0 = time.perf_counter()
            w.step()
            t1 = time.perf_counter()
            step_after[viewed_before].append(t1 - t0)
            viewed_before = draw.random() < 0.5
            if viewed_before:
                for name in ARRAYS:
                    total += float(np.sum(getattr(w, name)))
                sums.append(time.perf_counter() - t1)
        # Medians: a VM's hiccup lands on one step.
        return (statistics.median(step_after[False]), statistics.median(step_after[True]),
                statistics.median(sums))

    cpp, py, alone, after_sums, sums = [], [], [], [], []
    for _ in range(args.rounds):
        cpp.append(cpp_round())
        py.append(python_advance_round())
        a, v, sm = python_views_round()
        alone.append(a)
        after_sums.append(v)
        sums.append(sm)
    os.unlink(scene_file)
    viewed = [v + sm for v, sm in zip(after_sums, sums)]
    result = {
        "scene": "seed20k", "threads": args.threads, "rounds": args.rounds, "steps": args.steps,
        "cpp_bench_steps_per_s": statistics.median(cpp),
        "python_advance_steps_per_s": statistics.median(py),
        "python_over_cpp": statistics.median(py) / statistics.median(cpp),
        "paired_ratios": [p_ / c for p_, c in zip(py, cpp)],
        "step_ms": 1e3 * statistics.median(alone),
        "step_after_views_and_sums_ms": 1e3 * statistics.median(after_sums),
        "views_and_sums_ms": 1e3 * statistics.median(sums),
        "step_with_views_and_sums_ms": 1e3 * statistics.median(viewed),
        "views_and_sums_share_of_a_step": statistics.median(viewed) / statistics.median(alone) - 1,
        "cpp_rounds": cpp, "python_rounds": py,
    }
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
