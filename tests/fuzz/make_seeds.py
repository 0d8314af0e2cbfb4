#!/usr/bin/env python3
"""Writes the scene fuzzer's generated seeds into tests/fuzz/corpus/scene/: what byte
mutations rarely reach, kept under the 128 KiB the fuzz runs allow an input. Deep nesting
about the loader's 256-level limit (as the whole file and inside "bodies", "fluid" and
"solver"), long arrays (probes, blocks, numbers) and long strings. Run from the repository
root; the files are committed."""
import json
import os

OUT = "tests/fuzz/corpus/scene"
BASE = {"duration": 0.01, "solver": {"particle_spacing": 0.05},
        "container": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.5, 0.2, 0.5]}}]}


def nest(depth, kind, inner="0"):
    opens, close = ("[", "]") if kind == "arrays" else ('{"a": ', "}")
    return opens * depth + inner + close * depth


def scene_with(key, raw_value):
    text = json.dumps({k: v for k, v in BASE.items() if k != key})
    return text[:-1] + ', "%s": %s}' % (key, raw_value)


def write(name, text):
    with open(os.path.join(OUT, name), "w") as f:
        f.write(text)


for kind in ("arrays", "objects"):
    for depth in (255, 256, 257, 5000):
        write(f"nest_{kind}_{depth}.json", nest(depth, kind))
        for key in ("bodies", "fluid", "solver"):
            write(f"nest_{kind}_{depth}_in_{key}.json", scene_with(key, nest(depth, kind)))
probes = [{"name": f"p{k}", "type": "pressure", "position": [0.25, 0.1, 0.25]}
          for k in range(1500)]
write("long_probes.json", json.dumps(dict(BASE, probes=probes)))
blocks = [{"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]}} for _ in range(1500)]
write("long_fluid.json", json.dumps(dict(BASE, fluid=blocks)))
write("long_numbers.json", scene_with("solver", json.dumps({"gravity": [0.0] * 20000})))
write("long_name.json", json.dumps(dict(BASE, name="n" * 100000)))
write("long_key.json", scene_with("k" * 100000, "1"))
