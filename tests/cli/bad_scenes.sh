#!/usr/bin/env bash
# Bad input: exit status 2 and a one-line message naming the file, the key and the value.
set -u
buoy=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0

expect() {  # expect NAME EXPECTED_SUBSTRING -- ARGS...
    local name=$1 want=$2
    shift 3
    local err
    err=$("$buoy" "$@" 2>&1 >/dev/null)
    local code=$?
    if [ $code -ne 2 ]; then
        echo "FAIL $name: exit $code, expected 2 ($err)"; failures=$((failures + 1))
    elif ! grep -qF -- "$want" <<<"$err"; then
        echo "FAIL $name: message '$err' lacks '$want'"; failures=$((failures + 1))
    elif [ "$(wc -l <<<"$err")" -ne 1 ]; then
        echo "FAIL $name: message is not one line: $err"; failures=$((failures + 1))
    else
        echo "ok   $name: $err"
    fi
}

ok='"container": {"min": [0,0,0], "max": [1,1,0.5]}, "fluid": [{"box": {"min": [0,0,0], "max": [0.3,0.3,0.5]}}]'
printf '{"container": {"min": [0,0,0], "max": [1,1,1]},\n  "fluid": [' > "$dir/malformed.json"
printf '{%s, "solver": {"particle_spacing": -0.02}}' "$ok" > "$dir/spacing.json"
printf '{%s, "solver": {"viscosity": "thick"}}' "$ok" > "$dir/type.json"
printf '{%s, "gravity": [0, -9.81, 0]}' "$ok" > "$dir/unknown.json"
printf '{"container": {"min": [0,0,0], "max": [1,1,0.5]}, "fluid": [{"box": {"min": [0,0,0], "max": [2,0.3,0.5]}}]}' > "$dir/outside.json"
printf '{%s, "solver": {"particle_spacing": 0.00005}}' "$ok" > "$dir/huge.json"
# So fine that the particle count overflows 64-bit integers: refused, not wrapped round.
printf '{%s, "solver": {"particle_spacing": 1e-9}}' "$ok" > "$dir/tiny.json"

printf '{%s, "bodies": [{"name": "ball", "shape": "cone", "radius": 0.1, "density": 500, "position": [0.5, 0.5, 0.25]}]}' "$ok" > "$dir/shape.json"
printf '{%s, "bodies": [{"name": "ball", "shape": "sphere", "radius": -0.1, "density": 500, "position": [0.5, 0.5, 0.25]}]}' "$ok" > "$dir/radius.json"
printf '{%s, "bodies": [{"name": "crate", "shape": "box", "size": [0.1, 0.1, 0.1], "density": 0, "position": [0.5, 0.5, 0.25]}]}' "$ok" > "$dir/density.json"
printf '{%s, "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.1, "density": 500, "position": [1.5, 0.5, 0.25]}]}' "$ok" > "$dir/body_outside.json"
expect body_shape "$dir/shape.json: bodies[0].shape: body \"ball\": must be \"sphere\", \"box\" or \"mesh\" (got \"cone\")" -- run "$dir/shape.json" --out "$dir/o"
expect body_radius "bodies[0].radius: body \"ball\": must be > 0 (got -0.1)" -- run "$dir/radius.json" --out "$dir/o"
expect body_density "bodies[0].density: body \"crate\": must be > 0 (got 0)" -- run "$dir/density.json" --out "$dir/o"
expect body_outside "bodies[0].position: body \"ball\": the body lies (partly) outside the container" -- run "$dir/body_outside.json" --out "$dir/o"
expect malformed "$dir/malformed.json:2:" -- run "$dir/malformed.json" --out "$dir/o"
expect spacing "$dir/spacing.json: solver.particle_spacing: must be > 0 (got -0.02)" -- run "$dir/spacing.json" --out "$dir/o"
expect type "solver.viscosity: must be a number (got \"thick\")" -- run "$dir/type.json" --out "$dir/o"
expect unknown "gravity: unknown key" -- run "$dir/unknown.json" --out "$dir/o"
expect outside "fluid[0].box: block lies (partly) outside the container" -- run "$dir/outside.json" --out "$dir/o"
expect huge "solver.particle_spacing: " -- run "$dir/huge.json" --out "$dir/o"
# 100,000 nested arrays: refused before parsing (it used to overflow the stack).
python3 -c 'print("[" * 100000 + "]" * 100000)' > "$dir/deep.json"
expect deep_nesting "$dir/deep.json:1:257: arrays and objects nested deeper than 256 levels" -- run "$dir/deep.json" --out "$dir/o"
# 10,000 and 1,000,000 levels of arrays and of objects, as the whole file and as the value of
# "bodies", "fluid" and "solver": refused with the line, the column and the limit.
for depth in 10000 1000000; do
    for kind in arrays objects; do
        for place in file bodies fluid solver; do
            deep="$dir/deep_${kind}_$place.json"
            # Writes the file and prints the column where the nesting passes 256 levels.
            column=$(python3 - "$deep" $depth $kind $place "$ok" <<'PY'
import sys
path, depth, kind, place, ok = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
opens, close = ("[", "]") if kind == "arrays" else ('{"a": ', "}")
deep = opens * depth + "0" + close * depth
if place == "fluid":
    ok = ok.replace('"fluid"', '"was"')
text = deep if place == "file" else "{" + ok + ', "%s": %s}' % (place, deep)
open(path, "w").write(text)
level, quoted = 0, False
for k, c in enumerate(text):
    if c == '"':
        quoted = not quoted
    elif not quoted and c in "]}":
        level -= 1
    elif not quoted and c in "[{":
        level += 1
        if level == 257:
            print(k + 1)
            break
PY
)
            expect "deep_${depth}_${kind}_$place" "$deep:1:$column: arrays and objects nested deeper than 256 levels" -- run "$deep" --out "$dir/o"
        done
    done
done
printf '{"container": {"min": [0,0,0], "max": [1,1,1]}, "emitters": [{"position": [0.5,0.9,0.5], "max_particles": 1000000000000}]}' > "$dir/nozzle_budget.json"
expect nozzle_budget "$dir/nozzle_budget.json: emitters[0].max_particles: is more than the 2e9 particles this build supports (got 1000000000000)" -- run "$dir/nozzle_budget.json" --out "$dir/o"
expect tiny "solver.particle_spacing: 1e-09 gives 4.5e+25 particles, beyond the 2e9" -- run "$dir/tiny.json" --out "$dir/o"
# Files that never end are read up to the documented limit, not until memory runs out: a
# scene, a body's OBJ file, and an OBJ file whose material library is such a file.
expect endless_scene "/dev/zero: larger than 256 MiB, the limit for a scene file" -- run /dev/zero --out "$dir/o"
printf '{%s, "bodies": [{"name": "hull", "shape": "mesh", "mesh": "/dev/zero", "density": 500, "position": [0.5, 0.5, 0.25]}]}' "$ok" > "$dir/endless_mesh.json"
expect endless_mesh "OBJ file '/dev/zero' is larger than 256 MiB, the limit for a mesh file" -- run "$dir/endless_mesh.json" --out "$dir/o"
printf 'mtllib ../../../../../../../../../../dev/zero\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' > "$dir/tetra.obj"
printf '{%s, "bodies": [{"name": "tetra", "shape": "mesh", "mesh": "tetra.obj", "density": 500, "position": [0.5, 0.5, 0.25]}]}' "$ok" > "$dir/mtllib.json"
if timeout 60 "$buoy" run "$dir/mtllib.json" --out "$dir/mtl" --duration 0.01 --quiet; then
    echo "ok   mtllib: an OBJ's material library is not read"
else
    echo "FAIL mtllib: exit $? for an OBJ naming /dev/zero as its material library"; failures=$((failures + 1))
fi
# A mesh whose sampling would test 2e10 point-triangle pairs (an hour of work): refused.
python3 - "$dir/ball.obj" <<'PY'
import math, sys
n, m, r = 100, 100, 0.1  # a UV sphere of 19,800 triangles
v = [(0, r, 0)] + [(r * math.sin(math.pi * i / n) * math.cos(2 * math.pi * j / m), r * math.cos(math.pi * i / n),
                    r * math.sin(math.pi * i / n) * math.sin(2 * math.pi * j / m)) for i in range(1, n) for j in range(m)] + [(0, -r, 0)]
f = [(1, 2 + (j + 1) % m, 2 + j) for j in range(m)]
for i in range(n - 2):
    for j in range(m):
        a, b = 2 + i * m + j, 2 + i * m + (j + 1) % m
        f += [(a, b, b + m), (a, b + m, a + m)]
f += [(len(v), 2 + (n - 2) * m + j, 2 + (n - 2) * m + (j + 1) % m) for j in range(m)]
with open(sys.argv[1], "w") as out:
    out.writelines("v %g %g %g\n" % p for p in v)
    out.writelines("f %d %d %d\n" % t for t in f)
PY
printf '{"solver": {"particle_spacing": 0.002}, "container": {"min": [0,0,0], "max": [0.4,0.4,0.4]}, "bodies": [{"name": "ball", "shape": "mesh", "mesh": "ball.obj", "density": 500, "position": [0.2, 0.2, 0.2]}]}' > "$dir/fine_mesh.json"
expect mesh_work "$dir/fine_mesh.json: bodies[0].mesh: body \"ball\": 19800 triangles over 1e+06 lattice points at solver.particle_spacing 0.002 make 1.98e+10 point-triangle tests, more than the 2e+09 its sampling may take" -- run "$dir/fine_mesh.json" --out "$dir/o"
expect missing "no/such/scene.json: cannot open scene file" -- run no/such/scene.json --out "$dir/o"
expect folder "$dir: is a folder, not a scene file" -- run "$dir" --out "$dir/o"
expect threads "--threads" -- run "$dir/spacing.json" --threads 0
expect duration_nan "--duration: must be a finite number of seconds > 0 (got 'nan')" -- run tests/scenes/small_dam.json --duration nan
expect duration_zero "--duration: must be a finite number of seconds > 0 (got '0')" -- run tests/scenes/small_dam.json --duration 0
expect screenshot_after "--screenshot-after: must be a finite number of seconds >= 0 (got '-1')" -- view tests/scenes/small_dam.json --screenshot-after -1
expect subcommand "'frobnicate' is not a command: run, bench, view" -- frobnicate
# Not an error: --version prints the version and exits 0.
version=$("$buoy" --version) && grep -qx "buoy [0-9]*\.[0-9]*\.[0-9]*" <<<"$version" || { echo "FAIL version: '$version'"; failures=$((failures + 1)); }
exit $((failures > 0))
