#!/usr/bin/env python3
"""The first sloshing mode's period in tests/sloshing_test.cpp's tank (40 x 12 x 4 particles,
shaken for one period, then free) under a given solver.artificial_viscosity, against linear
theory. The period is read from the zero crossings of the fluid's centre of mass over
t = 1 to 4 s (the test fits it otherwise, and reads a constant alpha's a little differently).

    PYTHONPATH=build/python /usr/bin/python3 bench/sloshing_period.py 0.02
    PYTHONPATH=build/python /usr/bin/python3 bench/sloshing_period.py \\
        '{"model": "morris_monaghan1997", "alpha_max": 0.1, "decay": 0.02}'
"""
import argparse
import json
import math

import buoy
import numpy as np

LENGTH, DEPTH, G = 0.4, 0.12, 9.81


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("artificial_viscosity", help="the key's value, as JSON")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    scene = {"solver": {"method": "wcsph", "particle_spacing": 0.01, "viscosity": 0.001,
                        "artificial_viscosity": json.loads(args.artificial_viscosity)},
             "container": {"min": [0, 0, 0], "max": [LENGTH, 0.3, 0.04],
                           "motion": {"axis": [1, 0, 0], "amplitude": 0.01, "frequency": 1.2,
                                      "cycles": 1}},
             "fluid": [{"box": {"min": [0, 0, 0], "max": [LENGTH, DEPTH, 0.04]}}]}
    world = buoy.World(scene, threads=args.threads)
    t, x = [], []
    for i in range(301):
        world.advance_to(1.0 + 0.01 * i)
        t.append(world.time)
        x.append(float(np.mean(world.x)) - 0.5 * LENGTH)
    crossings = [t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
                 for i in range(len(x) - 1) if x[i] * x[i + 1] < 0]
    period = 2 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    k = math.pi / LENGTH
    theory = 2 * math.pi / math.sqrt(G * k * math.tanh(k * DEPTH))
    print(json.dumps({"artificial_viscosity": json.loads(args.artificial_viscosity),
                      "period": round(period, 4), "half_periods": len(crossings) - 1,
                      "theory": round(theory, 4),
                      "difference_percent": round(100 * (period / theory - 1), 2),
                      "amplitude_mm": round(1e3 * float(np.max(np.abs(x))), 2)}))


if __name__ == "__main__":
    main()
