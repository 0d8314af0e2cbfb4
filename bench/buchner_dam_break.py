#!/usr/bin/env python3
"""scenes/buchner_2002.json against Buchner's wall pressures (tests/data/buchner_2002_pressure.csv)
with summed and diffused density and several artificial viscosities (each variant names its
keys, so the figures do not move with the defaults), at H/40 and H/60 (or --levels).
Prints, per run and sensor, the RMS error over t sqrt(g/H) in [2, 7.3] of the pressure
averaged over +-0.05 in that time, its mean over [3.3, 5] (the plateau after the impact) and
its first peak (t sqrt(g/H) < 3.3) with its time. Figures: docs/notes/2026-12-24-density-diffusion.md
and docs/notes/2026-12-24-artificial-viscosity.md.

    python3 bench/buchner_dam_break.py --buoy build/buoy --out /tmp/buchner [--levels 40 60]
"""
import argparse, csv, json, math, os, re, subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
H, G = 0.6, 9.81
SUMMED = {"density": "summation"}
DIFFUSED = {"density": "continuity", "density_diffusion": 0.1}


def SWITCH(alpha_max, decay=0.2):  # Morris & Monaghan's switch
    return {"model": "morris_monaghan1997", "alpha_min": 0.0, "alpha_max": alpha_max,
            "decay": decay}


VARIANTS = {"summed": {**SUMMED, "artificial_viscosity": 0.0},
            "summed_alpha0.01": {**SUMMED, "artificial_viscosity": 0.01},
            "summed_alpha0.02": {**SUMMED, "artificial_viscosity": 0.02},
            "summed_alpha0.05": {**SUMMED, "artificial_viscosity": 0.05},
            "summed_switch0.05": {**SUMMED, "artificial_viscosity": SWITCH(0.05)},
            "summed_switch0.1": {**SUMMED, "artificial_viscosity": SWITCH(0.1)},
            "summed_switch0.2": {**SUMMED, "artificial_viscosity": SWITCH(0.2)},
            "diffused": {**DIFFUSED, "artificial_viscosity": 0.0},
            "diffused_alpha0.02": {**DIFFUSED, "artificial_viscosity": 0.02}}


def variant(name):
    """VARIANTS[name], or for summed_switchA_decayL (and the same with alpha_minM after
    "summed_switchA"): the switch with alpha_max A, decay L (and alpha_min M)."""
    if name in VARIANTS:
        return VARIANTS[name]
    m = re.fullmatch(r"summed_switch([0-9.]+)(?:_min([0-9.]+))?_decay([0-9.]+)", name)
    if not m:
        raise SystemExit(f"unknown variant {name}")
    keys = SWITCH(float(m[1]), float(m[3]))
    keys["alpha_min"] = float(m[2] or 0.0)
    return {**SUMMED, "artificial_viscosity": keys}


def experiment():
    data = {}
    with open(os.path.join(HERE, "..", "tests", "data", "buchner_2002_pressure.csv")) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            data.setdefault(row["sensor"], []).append((float(row["time"]), float(row["value"])))
    return data


def scene_at(level, keys):
    scene = json.load(open(os.path.join(HERE, "..", "scenes", "buchner_2002.json")))
    s = H / level
    scene["solver"].update(keys, particle_spacing=s)
    scene["container"]["max"][2] = scene["fluid"][0]["box"]["max"][2] = 4 * s
    for probe in scene["probes"]:
        if probe["type"] == "pressure":
            probe["position"][2] = 2 * s
        else:
            probe["position"][1] = 2 * s
    scene["output"].update(particles="none", checkpoint=False)
    return scene


def interpolate(t, v, x):
    for i in range(1, len(t)):
        if t[i] >= x:
            a = (x - t[i - 1]) / (t[i] - t[i - 1])
            return v[i - 1] + a * (v[i] - v[i - 1])
    return v[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--buoy", default="build/buoy")
    ap.add_argument("--out", required=True)
    ap.add_argument("--levels", type=int, nargs="+", default=[40, 60])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    data = experiment()
    scale = math.sqrt(G / H)
    for level in args.levels:
        for name in args.variants:
            path = os.path.join(args.out, f"{name}_H{level}.json")
            json.dump(scene_at(level, variant(name)), open(path, "w"))
            run = path[:-5]
            subprocess.run([args.buoy, "run", path, "--out", run, "--quiet"], check=True)
            rows = list(csv.DictReader(open(os.path.join(run, "probes.csv"))))
            t = [float(r["time"]) * scale for r in rows]
            parts = []
            for sensor in ("P1", "P2"):
                p = [float(r[sensor]) / (1000 * G * H) for r in rows]
                mean = [sum(q for q, u in zip(p, t) if abs(u - ti) <= 0.05) /
                        sum(1 for u in t if abs(u - ti) <= 0.05) for ti in t]
                errors = [interpolate(t, mean, te) - pe for te, pe in data[sensor] if 2 <= te <= 7.3]
                rms = math.sqrt(sum(e * e for e in errors) / len(errors))
                plateau = [m for m, u in zip(mean, t) if 3.3 <= u <= 5.0]
                first = max((m, u) for m, u in zip(mean, t) if u < 3.3)
                parts.append(f"{sensor} RMS {rms:.3f}, plateau {sum(plateau) / len(plateau):.3f}, "
                             f"first peak {first[0]:.3f} at {first[1]:.2f}")
            print(f"H/{level} {name}: " + "; ".join(parts), flush=True)
    for sensor, points in data.items():
        plateau = [v for u, v in points if 3.3 <= u <= 5.0]
        first = max((v, u) for u, v in points if u < 3.3)
        print(f"experiment {sensor}: plateau {sum(plateau) / len(plateau):.3f}, first peak "
              f"{first[0]:.3f} at {first[1]:.2f}")


if __name__ == "__main__":
    main()
