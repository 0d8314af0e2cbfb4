#!/usr/bin/env python3
"""Checks Buoy's layering (src/CMakeLists.txt): every folder of src/ belongs to a layer, and a
file includes project headers of its own folder or of folders below it, never above; the
folders' include graph has no cycle; the core includes nothing of GL, windows or the command
line.

Usage: check_layers.py ROOT        checks ROOT/src (and ROOT/include, the public API)
       check_layers.py --self-test checks that trees with an upward include, a cycle and a GL
                                   header in the core are refused
Exit status 0 when the tree is layered, 1 with one line per violation otherwise.
"""
import pathlib
import re
import sys
import tempfile

# Bottom to top: (unit, rank, library). A unit is a folder of src/ (sph with its sub-folder
# sph/simd) or a public header of include/buoy/; units of one rank may include each other's
# headers only where that makes no cycle (a public header and the folder that implements it).
UNITS = [
    ("buoy/scene.hpp", 0, "core"),  # the scene definition, with the mesh shape
    ("buoy/mesh_shape.hpp", 0, "core"),
    ("buoy/errors.hpp", 0, "core"),
    ("buoy/version.hpp", 0, "core"),  # generated from version.hpp.in
    ("base", 1, "core"),
    ("scene", 2, "core"),
    ("sph", 3, "core"),
    ("boundary", 4, "core"),
    ("bodies", 5, "core"),
    ("sim", 6, "core"),
    ("buoy/world.hpp", 7, "core"),  # the public World, implemented in src/api
    ("api", 7, "core"),
    ("io", 8, "io"),
    ("buoy/output.hpp", 8, "io"),  # the public writers, implemented in src/io
    ("parallel", 8, "parallel"),  # a world split over MPI processes, over the core
    ("buoy/parallel.hpp", 8, "parallel"),  # the public split World, implemented in src/parallel
    ("buoy/buoy.hpp", 9, "io"),  # everything public
    ("python", 10, "python"),  # the Python module, over the public API and io
    ("render", 10, "render"),
    ("viewer", 11, "viewer"),
    ("app", 12, "app"),
]
RANK = {name: rank for name, rank, _ in UNITS}
LAYER = {name: layer for name, _, layer in UNITS}
# System headers the core must not include: GL, EGL, windows, the panel, the command line.
FORBIDDEN_IN_CORE = re.compile(r"#\s*include\s*<(epoxy/|GL/|GLES|EGL/|GLFW/|imgui|backends/imgui|CLI/|X11/)")
PROJECT_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([A-Za-z_]+)/([^">]+)[">]')
SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}


def unit_of(path: pathlib.Path, base: pathlib.Path) -> str:
    """src/sph/simd/x.cpp -> sph; include/buoy/world.hpp -> buoy/world.hpp."""
    parts = path.relative_to(base).parts
    return "/".join(parts[:2]) if parts[0] == "buoy" else parts[0]


def sources(root: pathlib.Path):
    for base in (root / "src", root / "include"):
        if not base.is_dir():
            continue
        for path in sorted(base.rglob("*")):
            if path.suffix in SOURCE_SUFFIXES and path.is_file():
                yield base, path


def find_cycles(graph: dict) -> list:
    """The strongly connected components of more than one folder (Tarjan)."""
    index, low, on_stack, stack, result = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                result.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return result


def check(root: pathlib.Path) -> list:
    problems = []
    graph = {}
    for base, path in sources(root):
        folder = unit_of(path, base)
        where = path.relative_to(root)
        if folder not in RANK:
            problems.append(f"{where}: '{folder}' is in no layer (add it to {__file__})")
            continue
        text = path.read_text(errors="replace")
        for number, line in enumerate(text.splitlines(), 1):
            if LAYER[folder] == "core" and FORBIDDEN_IN_CORE.search(line):
                problems.append(f"{where}:{number}: the core includes {line.strip()}")
            m = PROJECT_INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if target == "buoy":
                target = "buoy/" + m.group(2)
                if target not in RANK:
                    problems.append(f"{where}:{number}: includes {target}, a public header in no layer")
                    continue
            elif target not in RANK:
                continue
            if target != folder:
                graph.setdefault(folder, set()).add(target)
            if RANK[target] > RANK[folder]:
                problems.append(
                    f"{where}:{number}: {folder} ({LAYER[folder]}) includes {m.group(1)}/{m.group(2)}"
                    f" of the higher {target} ({LAYER[target]})")
    for cycle in find_cycles(graph):
        problems.append("folders include each other in a circle: " + " <-> ".join(cycle))
    return problems


def self_test() -> int:
    cases = {
        "an upward include": {"src/sph/a.hpp": '#include "sim/world.hpp"\n',
                              "src/sim/world.hpp": "\n"},
        "a cycle": {"src/sph/a.hpp": '#include "scene/b.hpp"\n',
                    "src/scene/b.hpp": '#include "sph/a.hpp"\n'},
        "GL in the core": {"src/sim/w.cpp": "#include <epoxy/gl.h>\n"},
        "a folder in no layer": {"src/extra/x.cpp": "\n"},
        "a public header including the core's internals": {
            "include/buoy/scene.hpp": '#include "sph/kernels.hpp"\n', "src/sph/kernels.hpp": "\n"},
        "the core including the public writers": {
            "src/sim/w.cpp": '#include "buoy/output.hpp"\n', "include/buoy/output.hpp": "\n"},
    }
    failed = 0
    for name, files in cases.items():
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            for rel, text in files.items():
                (root / rel).parent.mkdir(parents=True, exist_ok=True)
                (root / rel).write_text(text)
            problems = check(root)
            if not problems:
                print(f"self-test: a tree with {name} was not refused")
                failed += 1
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "src/sim").mkdir(parents=True)
        (root / "src/sim/w.cpp").write_text('#include "sph/a.hpp"\n#include <vector>\n')
        (root / "src/sph").mkdir(parents=True)
        (root / "src/sph/a.hpp").write_text('#include <buoy/scene.hpp>\n')
        (root / "include/buoy").mkdir(parents=True)
        (root / "include/buoy/scene.hpp").write_text('#include "buoy/mesh_shape.hpp"\n')
        if check(root):
            print("self-test: a layered tree was refused")
            failed += 1
    print(f"{len(cases) + 1 - failed} passed, {failed} failed")
    return 1 if failed else 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(pathlib.Path(sys.argv[1]))
    for p in problems:
        print(p)
    if not problems:
        print("layers: every include goes down a layer or stays in its folder; no cycles")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
