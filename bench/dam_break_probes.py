#!/usr/bin/env python3
"""The dam break scene with gauges and a far-wall sensor face read at 1 kHz, summed against
diffused continuity density, at two spacings: the figures of
docs/notes/2026-12-24-density-diffusion.md.

    python3 bench/dam_break_probes.py --buoy build/buoy --out /tmp/dam_probes
"""
import argparse, csv, json, math, os, subprocess

VARIANTS = {"summed": {}, "diffused": {"density_diffusion": 0.1},
            "summed_alpha0": {"artificial_viscosity": 0.0},
            "diffused_alpha0": {"density_diffusion": 0.1, "artificial_viscosity": 0.0}}


def noise(t, p, lo=0.6, hi=2.0, w=10):  # RMS about the 2w + 1 rows' running mean
    out = [(p[i] - sum(p[i - w:i + w + 1]) / (2 * w + 1)) ** 2
           for i in range(w, len(p) - w) if lo <= t[i] <= hi]
    return math.sqrt(sum(out) / len(out))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--buoy", default="build/buoy")
    ap.add_argument("--out", required=True)
    ap.add_argument("--scene", default=os.path.join(os.path.dirname(__file__), "..", "scenes",
                                                     "dam_break.json"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    base = json.load(open(args.scene))
    base["probes"] = [{"name": "H1", "type": "height", "position": [0.5, 0.25]},
                      {"name": "H_back", "type": "height", "position": [0.15, 0.25]},
                      {"name": "P_face", "type": "pressure", "position": [1.0, 0.05, 0.25],
                       "diameter": 0.09, "normal": [-1, 0, 0]}]
    base["output"] = {"fps": 10, "probe_fps": 1000, "particles": "none", "checkpoint": False}
    rows = {}
    for name, keys in VARIANTS.items():
        for level, spacing in (("coarse", 0.02), ("fine", 0.02 / 1.5)):
            if level == "fine" and name.endswith("alpha0"):
                continue
            scene = json.loads(json.dumps(base))
            scene["solver"].update(keys, particle_spacing=spacing)
            path = os.path.join(args.out, f"{name}_{level}.json")
            json.dump(scene, open(path, "w"))
            run = os.path.join(args.out, f"{name}_{level}")
            subprocess.run([args.buoy, "run", path, "--out", run, "--quiet", "--threads", "1"],
                           check=True)
            table = list(csv.DictReader(open(os.path.join(run, "probes.csv"))))
            t = [float(r["time"]) for r in table]
            v = {k: [float(r[k]) for r in table] for k in ("H1", "H_back", "P_face")}
            rows[(name, level)] = (t, v)
            peak = max(p for p, tt in zip(v["P_face"], t) if tt < 1.0)
            print(f"{name} {level}: sensor noise {noise(t, v['P_face']):.0f} Pa, H1 noise "
                  f"{1000 * noise(t, v['H1']):.1f} mm, largest sensor row before 1 s "
                  f"{peak / 1000:.1f} kPa")
    for name in ("summed", "diffused"):
        (_, c), (_, f) = rows[(name, "coarse")], rows[(name, "fine")]
        parts = []
        for k, scale, unit in (("H1", 1000, "mm"), ("H_back", 1000, "mm"), ("P_face", 1e-3, "kPa")):
            m = min(len(c[k]), len(f[k]))
            d = math.sqrt(sum((c[k][i] - f[k][i]) ** 2 for i in range(m)) / m)
            parts.append(f"{k} {d * scale:.1f} {unit}")
        print(f"{name}: coarse against fine, RMS over the run: " + ", ".join(parts))


if __name__ == "__main__":
    main()
