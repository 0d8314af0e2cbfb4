#!/usr/bin/env bash
# A simulation that diverges stops with exit 3 and a message naming the step and time; the
# frames written before stay valid.
set -u
buoy=$1 python=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# A fixed step 50 times the stable one: the dam breaks and the solution explodes.
cat > "$dir/unstable.json" <<'JSON'
{"duration": 1.0,
 "solver": {"particle_spacing": 0.02, "speed_of_sound": 30,
            "time_step": {"mode": "fixed", "fixed": 0.01, "max": 0.01}},
 "container": {"min": [0, 0, 0], "max": [0.6, 0.5, 0.2]},
 "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.3, 0.2]}}],
 "output": {"fps": 50}}
JSON
err=$("$buoy" run "$dir/unstable.json" --out "$dir/out" --quiet 2>&1 >/dev/null)
code=$?
[ $code -eq 3 ] || { echo "FAIL: exit $code, expected 3: $err"; exit 1; }
grep -qE "blew up at step [0-9]+, t = [0-9.]+ s" <<<"$err" || { echo "FAIL: message: $err"; exit 1; }
grep -q '"status": "blew_up"' "$dir/out/summary.json" || { echo "FAIL: summary status"; exit 1; }
grep -q 'solver.time_step.fixed (now 0.01 s)' <<<"$err" || { echo "FAIL: advice: $err"; exit 1; }
echo "ok: $err"
# A gravity beyond any planet's: the message names it rather than only the time step.
cat > "$dir/gravity.json" <<'JSON'
{"duration": 0.1, "solver": {"particle_spacing": 0.02, "gravity": [0, -1e38, 0]},
 "container": {"min": [0, 0, 0], "max": [0.6, 0.5, 0.2]},
 "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.3, 0.2]}}]}
JSON
err=$("$buoy" run "$dir/gravity.json" --out "$dir/gravity" --quiet 2>&1 >/dev/null)
code=$?
[ $code -eq 3 ] || { echo "FAIL: gravity: exit $code, expected 3: $err"; exit 1; }
grep -q "solver.gravity is 1e+38 m/s^2" <<<"$err" || { echo "FAIL: gravity message: $err"; exit 1; }
echo "ok: $err"
"$python" tests/cli/check_vtk.py "$dir/out" --min-frames 1 --any-density
