#!/usr/bin/env bash
# Ctrl-C (SIGINT) finishes the current frame, leaves every file valid and exits 130; SIGTERM
# stops after the current step, with the same files.
set -u
buoy=$1 python=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$buoy" run tests/scenes/small_dam.json --duration 60 --out "$dir" --quiet &
pid=$!
for _ in $(seq 1 600); do  # until a few frames exist (up to 60 s under sanitizers)
    [ -f "$dir/particles_00002.vtu" ] && break
    sleep 0.1
done
kill -INT $pid
wait $pid
code=$?
[ $code -eq 130 ] || { echo "FAIL: exit $code after SIGINT, expected 130"; exit 1; }
grep -q '"status": "interrupted"' "$dir/summary.json" || { echo "FAIL: summary status"; cat "$dir/summary.json"; exit 1; }
ls "$dir"/*.tmp 2>/dev/null && { echo "FAIL: temporary files left behind"; exit 1; }
rows=$(($(wc -l < "$dir/probes.csv") - 1))
frames=$(grep -c '<DataSet' "$dir/particles.pvd")
[ "$rows" -eq "$frames" ] || { echo "FAIL: $rows probe rows but $frames frames"; exit 1; }
"$python" tests/cli/check_vtk.py "$dir" --min-frames 3

# SIGTERM in the middle of a long frame (1 simulated second each): stops within the frame.
sed 's/"fps": 20/"fps": 1/' tests/scenes/small_dam.json > "$dir/long_frames.json"
"$buoy" run "$dir/long_frames.json" --duration 60 --out "$dir/term" --quiet &
pid=$!
for _ in $(seq 1 600); do
    [ -f "$dir/term/particles_00000.vtu" ] && break
    sleep 0.1
done
sleep 0.5
kill -TERM $pid
start=$(date +%s)
wait $pid
code=$?
took=$(($(date +%s) - start))
[ $code -eq 130 ] || { echo "FAIL: exit $code after SIGTERM, expected 130"; exit 1; }
[ $took -le 10 ] || { echo "FAIL: SIGTERM took $took s to stop the run"; exit 1; }
grep -q '"status": "interrupted"' "$dir/term/summary.json" || { echo "FAIL: SIGTERM summary"; exit 1; }
"$python" tests/cli/check_vtk.py "$dir/term" --min-frames 1
