#!/usr/bin/env bash
# --resume continues a run from its checkpoint: the frames, probes and body rows of a run
# stopped at 0.1 s and resumed to 0.2 s are bit for bit those of one run to 0.2 s (WCSPH with a
# nozzle and an obstacle; DFSPH with two bodies; two bodies in a shaken tank; the diffused
# continuity density with a nozzle and with bodies); a run stopped by Ctrl-C resumes to its end;
# a checkpoint of another scene, none, a damaged one or a run already at its end are refused
# with exit 2 and a message naming the file.
set -u
buoy=$1 python=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

same_run() {  # scene name: full run vs stopped and resumed, compared file by file
    local scene=$1 name=$2
    "$buoy" run "$scene" --duration 0.2 --out "$dir/$name-full" --quiet || fail "$name: full run"
    "$buoy" run "$scene" --duration 0.1 --out "$dir/$name-part" --quiet || fail "$name: first part"
    "$buoy" run "$scene" --duration 0.2 --out "$dir/$name-part" --resume --quiet ||
        fail "$name: resumed part"
    local n=0
    for f in "$dir/$name-full"/*.vtu "$dir/$name-full"/*.pvd "$dir/$name-full"/*.csv; do
        cmp -s "$f" "$dir/$name-part/$(basename "$f")" || fail "$name: $(basename "$f") differs"
        n=$((n + 1))
    done
    [ $n -ge 6 ] || fail "$name: only $n files compared"
    "$python" -c "import json, sys; t = json.load(open('$dir/$name-part/summary.json'))['resumed_at']; sys.exit(abs(t - 0.1) > 1e-6)" ||
        fail "$name: summary.json's resumed_at is not 0.1 s"
    echo "ok: $name: $n files identical after resuming at 0.1 s"
}
same_run tests/scenes/small_dam.json wcsph
sed 's/"solver": {/"solver": {"method": "dfsph", /' tests/scenes/small_bodies.json > "$dir/dfsph_bodies.json"
same_run "$dir/dfsph_bodies.json" dfsph
# A shaken tank: the step's gravity follows the clock, which the checkpoint restores.
sed 's/"max": \[0.4, 0.4, 0.3\]}/"max": [0.4, 0.4, 0.3], "motion": {"amplitude": 0.01, "frequency": 3, "axis": [1, 0.2, 0]}}/' \
    tests/scenes/small_bodies.json > "$dir/shaken_bodies.json"
grep -q '"motion"' "$dir/shaken_bodies.json" || fail "the shaken scene was not made"
same_run "$dir/shaken_bodies.json" shaken
# The diffused continuity density is carried in the checkpoint (with a nozzle, and bodies).
sed 's/"solver": {/"solver": {"density_diffusion": 0.1, /' tests/scenes/small_dam.json > "$dir/diffused_dam.json"
same_run "$dir/diffused_dam.json" diffused
sed 's/"solver": {/"solver": {"density_diffusion": 0.1, /' tests/scenes/small_bodies.json > "$dir/diffused_bodies.json"
same_run "$dir/diffused_bodies.json" diffused_bodies

# Ctrl-C, then --resume to the end: the run completes and ParaView's files stay consistent.
"$buoy" run tests/scenes/small_dam.json --duration 60 --out "$dir/int" --quiet &
pid=$!
for _ in $(seq 1 600); do
    [ -f "$dir/int/particles_00002.vtu" ] && break
    sleep 0.1
done
kill -INT $pid
wait $pid
[ $? -eq 130 ] || fail "the interrupted run did not exit 130"
stopped=$(grep -c '<DataSet' "$dir/int/particles.pvd")
"$buoy" run tests/scenes/small_dam.json --duration 0.5 --out "$dir/int" --resume --quiet ||
    fail "resuming the interrupted run"
grep -q '"status": "completed"' "$dir/int/summary.json" || fail "resumed run not completed"
rows=$(($(wc -l < "$dir/int/probes.csv") - 1))
frames=$(grep -c '<DataSet' "$dir/int/particles.pvd")
[ "$frames" -gt "$stopped" ] || fail "no frames added ($stopped before, $frames after)"
[ "$rows" -eq "$frames" ] || fail "$rows probe rows but $frames frames"
"$python" tests/cli/check_vtk.py "$dir/int" --min-frames "$frames"
echo "ok: interrupted after $stopped frames, resumed to $frames"

refused() {  # label, expected message, arguments
    local label=$1 expected=$2
    shift 2
    local err code
    err=$("$buoy" run "$@" --quiet 2>&1 >/dev/null)
    code=$?
    [ $code -eq 2 ] || fail "$label: exit $code, expected 2 ($err)"
    grep -qF -- "$expected" <<<"$err" || fail "$label: message '$err' lacks '$expected'"
    echo "ok: $label refused: $err"
}
cp tests/scenes/small_dam.json "$dir/edited.json"
"$buoy" run "$dir/edited.json" --duration 0.05 --out "$dir/edit" --quiet
sed -i 's/"viscosity": 0.01/"viscosity": 0.02/' "$dir/edited.json"
refused "edited scene" "was written for another version of $dir/edited.json" \
    "$dir/edited.json" --duration 0.1 --out "$dir/edit" --resume
refused "no folder" "$dir/none: no such folder" \
    tests/scenes/small_dam.json --out "$dir/none" --resume
[ ! -e "$dir/none" ] || fail "a refused --resume created its folder"
mkdir "$dir/empty"
refused "no checkpoint" "$dir/empty/checkpoint.bin: no checkpoint there" \
    tests/scenes/small_dam.json --out "$dir/empty" --resume
refused "at its end" "is at t = 0.2 s, and the run ends at 0.2 s: give a longer --duration" \
    tests/scenes/small_dam.json --duration 0.2 --out "$dir/wcsph-full" --resume
head -c 1000 "$dir/wcsph-part/checkpoint.bin" > "$dir/wcsph-part/cut" &&
    mv "$dir/wcsph-part/cut" "$dir/wcsph-part/checkpoint.bin"
refused "truncated" "checkpoint.bin: cannot continue from it: damaged or truncated (its checksum does not match)" \
    tests/scenes/small_dam.json --duration 0.3 --out "$dir/wcsph-part" --resume
"$buoy" run tests/scenes/small_dam.json --duration 0.05 --out "$dir/flip" --quiet
"$python" -c "
f = open('$dir/flip/checkpoint.bin', 'r+b'); f.seek(400); b = f.read(1); f.seek(400); f.write(bytes([b[0] ^ 1]))"
refused "one bit flipped" "cannot continue from it: damaged or truncated" \
    tests/scenes/small_dam.json --duration 0.3 --out "$dir/flip" --resume
sed 's/"fps": 20/"fps": 20, "checkpoint": false/' tests/scenes/small_dam.json > "$dir/no_checkpoint.json"
"$buoy" run "$dir/no_checkpoint.json" --duration 0.05 --out "$dir/nock" --quiet
[ ! -e "$dir/nock/checkpoint.bin" ] || fail "output.checkpoint false still wrote one"
refused "output.checkpoint false" "no checkpoint there" \
    "$dir/no_checkpoint.json" --duration 0.1 --out "$dir/nock" --resume
echo "not a checkpoint" > "$dir/wcsph-part/checkpoint.bin"
refused "not a checkpoint" "cannot continue from it: not a Buoy checkpoint" \
    tests/scenes/small_dam.json --duration 0.3 --out "$dir/wcsph-part" --resume
