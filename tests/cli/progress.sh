#!/usr/bin/env bash
# Progress: on a terminal a bar redrawn in place (carriage returns) that reaches 100 %; in a
# log, plain lines at every 10 %; nothing with --quiet.
set -u
buoy=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
scene=tests/scenes/small_dam.json
# `script` (bsdutils, always on Debian) gives the command a pseudo-terminal.
script -qec "$buoy run $scene --duration 0.05 --out $dir/tty" /dev/null > "$dir/tty.txt" 2>&1
grep -q $'\r\[#' "$dir/tty.txt" || { echo "FAIL: no bar redrawn in place on a terminal"; cat -v "$dir/tty.txt"; exit 1; }
grep -q '\[########################\] 100%' "$dir/tty.txt" || { echo "FAIL: bar does not reach 100 %"; exit 1; }
"$buoy" run $scene --duration 0.05 --out "$dir/log" > "$dir/log.txt" 2>&1
grep -q $'\r' "$dir/log.txt" && { echo "FAIL: carriage returns in a log"; exit 1; }
lines=$(grep -c '^buoy: .*% .*steps/s.*ETA' "$dir/log.txt")
[ "$lines" -ge 5 ] || { echo "FAIL: $lines progress lines in a log"; cat "$dir/log.txt"; exit 1; }
"$buoy" run $scene --duration 0.05 --out "$dir/quiet" --quiet > "$dir/quiet.txt" 2>&1
[ ! -s "$dir/quiet.txt" ] || { echo "FAIL: --quiet printed"; cat "$dir/quiet.txt"; exit 1; }
# Particles thrown out above an open top are removed, and the run says how many, as
# summary.json counts them.
cat > "$dir/spray.json" <<'JSON'
{"solver": {"particle_spacing": 0.02, "speed_of_sound": 30},
 "container": {"min": [0, 0, 0], "max": [0.4, 0.2, 0.2], "open_top": true},
 "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.1, 0.2]}, "velocity": [0, 6, 0]}],
 "output": {"fps": 10, "particles": "none"}}
JSON
"$buoy" run "$dir/spray.json" --duration 0.2 --out "$dir/spray" > "$dir/spray.txt" 2>/dev/null
lost=$(sed -n 's/.*"particles_lost": \([0-9]*\).*/\1/p' "$dir/spray/summary.json")
[ -n "$lost" ] && [ "$lost" -gt 0 ] || { echo "FAIL: the spray scene lost no particles ($lost)"; exit 1; }
grep -q "^buoy: $lost particles left the domain above the open top and were removed" "$dir/spray.txt" || { echo "FAIL: no line for the $lost particles lost"; cat "$dir/spray.txt"; exit 1; }
# A speed of sound that forces steps of picoseconds: one warning line naming the key and value.
sed 's/"speed_of_sound": 30/"speed_of_sound": 4.3e9/' $scene > "$dir/stiff.json"
"$buoy" run "$dir/stiff.json" --duration 1e-10 --out "$dir/stiff" --quiet 2> "$dir/stiff.txt"
code=$?
[ $code -eq 0 ] || { echo "FAIL: the stiff scene exited $code"; cat "$dir/stiff.txt"; exit 1; }
grep -q "^buoy: warning: .*stiff.json: solver.speed_of_sound = 4.3e+09 limits the time step to 1.86e-12 s (cfl s / c): each simulated second takes 5.37e+11 steps$" "$dir/stiff.txt" || { echo "FAIL: no warning for tiny steps"; cat "$dir/stiff.txt"; exit 1; }
# Without the key, the speed of sound is derived (10 x the expected top speed, here from a
# gravity of 1e38 m/s^2): the warning must say so rather than blame a key the scene lacks.
sed 's/"speed_of_sound": 30/"gravity": [0, -1e38, 0]/' $scene > "$dir/heavy.json"
"$buoy" run "$dir/heavy.json" --duration 1e-10 --out "$dir/heavy" --quiet 2> "$dir/heavy.txt"
grep -q "^buoy: warning: .*heavy.json: solver.speed_of_sound (not set; 10 x the scene's expected top speed) = [0-9.]*e+19 limits" "$dir/heavy.txt" || { echo "FAIL: the derived speed of sound is not named as such"; cat "$dir/heavy.txt"; exit 1; }
grep -q warning "$dir/log.txt" && { echo "FAIL: a warning for an ordinary scene"; exit 1; }
echo "ok: bar on a terminal, $lines plain lines in a log, silence with --quiet, $lost lost particles reported, tiny steps warned of"
