#!/usr/bin/env python3
"""A floating ball's draft against Archimedes' over a sweep of its density ratio.

For each ratio rho_s / rho_f a ball of radius R is held partly submerged while the water
settles, let go, and its draft (the free surface minus its lowest point, the World's
measure) averaged over the last half second; Archimedes' draft solves
(d/R)^2 (3 - d/R) / 4 = rho_s / rho_f. Writes a plot (matplotlib) and prints a table.

    PYTHONPATH=build/python python3 examples/python/archimedes_sweep.py [--out sweep.png]
        [--ratios 0.3 0.5 0.7] [--spacing 0.0125] [--duration 2.0] [--method dfsph]
"""
import argparse
import math

import buoy

R = 0.06  # ball radius [m]


def scene(ratio, spacing, method):
    solver = {"method": method, "particle_spacing": spacing, "viscosity": 0.05}
    if method == "dfsph":
        solver["time_step"] = {"max": 0.004}
    else:
        solver.update(speed_of_sound=20, artificial_viscosity=0.05)
    # Archimedes' draft, for the starting height: a quarter radius from it.
    d = archimedes_draft(ratio)
    return {
        "solver": solver,
        "container": {"min": [0, 0, 0], "max": [0.3, 0.4, 0.3]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.3, 0.2, 0.3]}}],
        "bodies": [{"name": "ball", "shape": "sphere", "radius": R, "density": 1000 * ratio,
                    "position": [0.15, 0.2 - d + R + 0.25 * R, 0.15], "hold_until": 0.2}],
    }


def archimedes_draft(ratio):
    lo, hi = 0.0, 2.0  # d / R: the submerged cap's share of the volume grows on [0, 2]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mid * mid * (3 - mid) / 4 < ratio else (lo, mid)
    return 0.5 * (lo + hi) * R


def settled_draft(ratio, spacing, duration, method, threads):
    world = buoy.World(scene(ratio, spacing, method), threads=threads)
    drafts, t = [], 0.0
    while t < duration - 1e-9:
        t += 0.025
        world.advance_to(t)
        if t >= duration - 0.5:
            drafts.append(world.bodies[0].draft)
    return sum(drafts) / len(drafts), len(world)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--ratios", type=float, nargs="+", default=[0.3, 0.4, 0.5, 0.6, 0.7])
    p.add_argument("--spacing", type=float, default=0.0125)
    p.add_argument("--duration", type=float, default=2.0)
    p.add_argument("--method", default="dfsph", choices=["wcsph", "dfsph"])
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--out", default="archimedes_sweep.png")
    args = p.parse_args()

    rows = []
    print(f"{'rho_s/rho_f':>11} {'Archimedes d/R':>15} {'Buoy d/R':>9} {'particles':>10}")
    for ratio in args.ratios:
        measured, particles = settled_draft(ratio, args.spacing, args.duration, args.method,
                                            args.threads)
        expected = archimedes_draft(ratio)
        rows.append((ratio, expected / R, measured / R))
        print(f"{ratio:11.2f} {expected / R:15.3f} {measured / R:9.3f} {particles:10d}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fine = [i / 100 for i in range(5, 100)]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(fine, [archimedes_draft(r) / R for r in fine], label="Archimedes")
    ax.plot([r[0] for r in rows], [r[2] for r in rows], "o", label=f"Buoy ({args.method})")
    ax.set_xlabel("density ratio rho_s / rho_f")
    ax.set_ylabel("draft d / R")
    ax.set_title(f"Floating ball, R = {R * 1000:.0f} mm, spacing {args.spacing * 1000:g} mm")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
