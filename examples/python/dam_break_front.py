#!/usr/bin/env python3
"""The surge front of a dam break over time, from the particle arrays with numpy.

Runs the Martin & Moyce collapse (scenes/martin_moyce.json) and, after every output frame,
reads the particles' positions in place (no copy) and takes the front as the furthest x of
the water near the floor, then prints it in the experiment's dimensionless units,
Z = front / a against T = t sqrt(2 g / a), beside the experiment's table.

    PYTHONPATH=build/python python3 examples/python/dam_break_front.py [--duration 0.3]
"""
import argparse
import csv
import math
import pathlib

import numpy as np

import buoy

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scene", default=str(ROOT / "scenes" / "martin_moyce.json"))
    p.add_argument("--duration", type=float, default=0.3)
    p.add_argument("--threads", type=int, default=0)
    args = p.parse_args()

    scene = buoy.load_scene(args.scene)
    world = buoy.World(scene, threads=args.threads)
    # The column's width a: its extent along x at the start.
    x, y = world.x, world.y  # views: they follow the world from step to step
    a = float(x.max() - x.min()) + scene.particle_spacing
    g = 9.81
    floor = float(y.min())
    print(f"{scene.source}: {len(world)} particles, column width a = {a:.4f} m")
    print(f"{'t [s]':>7} {'T':>6} {'Z':>6}")
    times, fronts = [], []
    frame_dt = 1.0 / scene.fps
    k = 0
    while world.time < args.duration - 1e-9:
        k += 1
        world.advance_to(min(args.duration, k * frame_dt))
        n = len(x)
        near_floor = y[:n] < floor + 2 * scene.particle_spacing
        # From the wall behind the column (x = 0), to the front particles' outer edge.
        front = float(x[:n][near_floor].max()) + 0.5 * scene.particle_spacing
        times.append(world.time)
        fronts.append(front / a)
        print(f"{world.time:7.3f} {world.time * math.sqrt(2 * g / a):6.2f} {front / a:6.2f}")
    table = ROOT / "tests" / "data" / "martin_moyce_1952.csv"
    if table.exists():
        with table.open() as f:
            rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
        front_rows = [(float(r[1]), float(r[2])) for r in rows if r[0] == "front"]
        print("Martin & Moyce (1952), n^2 = 2, and Buoy at the same T:")
        T = np.array(times) * math.sqrt(2 * g / a)
        for T_exp, Z_exp in front_rows:
            if T_exp <= T[-1]:
                print(f"  T {T_exp:5.2f}: experiment Z {Z_exp:5.2f}, Buoy {np.interp(T_exp, T, fronts):5.2f}")


if __name__ == "__main__":
    main()
