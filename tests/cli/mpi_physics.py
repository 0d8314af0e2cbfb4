#!/usr/bin/env python3
"""Two validations on 2 processes (`mpirun -np 2 buoy run`, the machine's SIMD path), with the
single-process tests' tolerances (tests/hydrostatic_test.cpp, tests/archimedes_test.cpp):

- the hydrostatic tank: after 1.5 s of settling, over 0.5 s, the column's height within 2 %
  of 0.2 m, the pressure at the bottom probe within 2 % of rho0 g (H - y), at mid-depth
  within 3 %; and the sensor face at mid-depth as one process reads it in the same run
  (within 0.1 %: its reading depends on where the steps are cut, which the frames do here
  every 0.025 s; one process reads +4.1 % here against +2.5 % in the validation test, whose
  3 % is that run's);
- Archimedes: a ball half as dense as water floats at a draft of one radius within 10 %, at
  rest (below 0.05 m/s) over the last 0.5 s of 2 s.

Usage: mpi_physics.py BUOY
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

from mpi_checks import check, finish

TIMEOUT = 600
G, RHO0 = 9.81, 1000.0
def run_split(buoy, scene, out, processes=2):
    # (Root in CI; and a process waiting for a message gives its core away, as the suite's
    # other tests run beside it.)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_mpi_yield_when_idle="1")
    path = f"{out}.json"
    with open(path, "w") as f:
        json.dump(scene, f)
    cmd = [buoy, "run", path, "--out", out, "--quiet", "--threads", "1"]
    if processes > 1:
        cmd = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(processes)] + cmd
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"FAIL: {path} on 2 processes exited {p.returncode}")
    with open(f"{out}/summary.json") as f:
        return json.load(f)


def rows(path):
    with open(path) as f:
        return [{k: (v if k == "name" else float(v)) for k, v in r.items()}
                for r in csv.DictReader(f)]


def face_mean_hydrostatic(h, yc, radius, strips=20000):
    """rho0 g (H - y) averaged over a vertical round face of `radius` centred at yc."""
    total = area = 0.0
    for k in range(strips):
        y = -radius + (k + 0.5) * 2.0 * radius / strips
        width = 2.0 * math.sqrt(radius * radius - y * y)
        total += width * RHO0 * G * max(0.0, h - (yc + y))
        area += width
    return total / area


def hydrostatic(buoy, tmp):
    scene = {
        "duration": 2.0,
        "solver": {"particle_spacing": 0.0125, "viscosity": 0.5, "speed_of_sound": 20},
        "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}],
        "probes": [{"name": "H", "type": "height", "position": [0.1, 0.05]},
                   {"name": "P_bottom", "type": "pressure", "position": [0.1, 0.00625, 0.05]},
                   {"name": "P_mid", "type": "pressure", "position": [0.1, 0.1, 0.05]},
                   {"name": "S_deep", "type": "pressure", "position": [0.0, 0.1, 0.05],
                    "diameter": 0.05, "normal": [1, 0, 0]}],
        "output": {"fps": 40, "particles": "none"},
    }
    summary = run_split(buoy, scene, f"{tmp}/hydrostatic")
    run_split(buoy, scene, f"{tmp}/hydrostatic_one", processes=1)

    def means(out):
        late = [r for r in rows(f"{out}/probes.csv") if r["time"] > 1.5 + 1e-9]
        return {k: sum(r[k] for r in late) / len(late) for k in ("H", "P_bottom", "P_mid",
                                                                 "S_deep")}, len(late)
    mean, samples = means(f"{tmp}/hydrostatic")
    one, _ = means(f"{tmp}/hydrostatic_one")
    h = mean["H"]
    bottom, mid = RHO0 * G * (h - 0.00625), RHO0 * G * (h - 0.1)
    deep = face_mean_hydrostatic(h, 0.1, 0.025)
    print(f"hydrostatic on 2 processes: H = {h:.4f} m, p_bottom {mean['P_bottom']:.1f} Pa "
          f"({bottom:.1f}), p_mid {mean['P_mid']:.1f} Pa ({mid:.1f}), face {mean['S_deep']:.1f} "
          f"Pa ({deep:.1f}; {100 * (mean['S_deep'] / deep - 1):+.2f} %), {samples} samples")
    check(abs(h - 0.2) <= 0.02 * 0.2, f"the column's height {h:.4f} m within 2 % of 0.2 m")
    check(abs(mean["P_bottom"] / bottom - 1) <= 0.02,
          f"bottom pressure {100 * (mean['P_bottom'] / bottom - 1):+.2f} % (2 %)")
    check(abs(mean["P_mid"] / mid - 1) <= 0.03,
          f"mid-depth pressure {100 * (mean['P_mid'] / mid - 1):+.2f} % (3 %)")
    check(abs(mean["S_deep"] / one["S_deep"] - 1) <= 0.001,
          f"mid-depth sensor face {mean['S_deep']:.1f} Pa, one process {one['S_deep']:.1f} Pa")
    check(summary["particles"] == 2048 and summary["particles_lost"] == 0,
          f"{summary['particles']} particles, {summary['particles_lost']} lost")


def archimedes(buoy, tmp):
    radius = 0.06
    scene = {
        "duration": 2.0,
        "solver": {"particle_spacing": 0.0125, "viscosity": 0.05, "speed_of_sound": 20,
                   "artificial_viscosity": 0.05},
        "container": {"min": [0, 0, 0], "max": [0.3, 0.4, 0.3]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.3, 0.2, 0.3]}}],
        "bodies": [{"name": "ball", "shape": "sphere", "radius": radius, "density": 500,
                    "position": [0.15, 0.218, 0.15], "hold_until": 0.2}],
        "coupling": {"method": "pressure"},
        "probes": [{"name": "H", "type": "height", "position": [0.02, 0.02]}],
        "output": {"fps": 40, "particles": "none"},
    }
    run_split(buoy, scene, f"{tmp}/archimedes")
    surface = {round(r["time"], 6): r["H"] for r in rows(f"{tmp}/archimedes/probes.csv")}
    drafts, speeds = [], []
    for r in rows(f"{tmp}/archimedes/bodies.csv"):
        if r["time"] < 1.5 - 1e-9:
            continue
        drafts.append((surface[round(r["time"], 6)] - (r["y"] - radius)) / radius)
        speeds.append(math.sqrt(r["vx"] ** 2 + r["vy"] ** 2 + r["vz"] ** 2))
    draft = sum(drafts) / len(drafts)
    print(f"Archimedes on 2 processes: draft d/R = {draft:.3f} (expected 1.000), "
          f"max speed over the last 0.5 s {max(speeds):.4f} m/s, {len(drafts)} samples")
    check(abs(draft - 1.0) <= 0.10, f"the half-density ball's draft {draft:.3f} R (1 +- 0.1)")
    check(max(speeds) < 0.05, f"the ball at rest: {max(speeds):.4f} m/s (< 0.05)")


def main():
    buoy = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        hydrostatic(buoy, tmp)
        archimedes(buoy, tmp)
    return finish()


if __name__ == "__main__":
    sys.exit(main())
