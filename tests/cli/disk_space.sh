#!/usr/bin/env bash
# A run whose frames would not fit on the disk at the scene's frame rate is warned about,
# with the figures, as soon as its first frame is written (and still runs); a run that fits
# gets no warning.
set -u
buoy=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$buoy" run tests/scenes/small_dam.json --duration 0.02 --out "$dir/short" --quiet 2> "$dir/short.err" ||
    fail "the short run failed: $(cat "$dir/short.err")"
! grep -q "warning" "$dir/short.err" || fail "a short run was warned: $(cat "$dir/short.err")"
echo "ok: a run that fits gets no warning"

# Ten million seconds of frames: far more than any disk holds.
"$buoy" run tests/scenes/small_dam.json --duration 1e7 --out "$dir/long" --quiet 2> "$dir/long.err" &
pid=$!
for _ in $(seq 1 600); do
    grep -q "free on its disk" "$dir/long.err" && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.1
done
kill -INT $pid 2> /dev/null
wait $pid
code=$?
warning=$(grep "warning" "$dir/long.err")
grep -qE -- "buoy: warning: --out $dir/long: the run's frames need about [0-9.]+ [KMGTPE]iB \([0-9]+ more frames of up to [0-9.]+ [KM]iB at output.fps [0-9]+\), more than the [0-9.]+ [KMGTPE]?i?B free on its disk" <<<"$warning" ||
    fail "no disk warning with its figures: $(cat "$dir/long.err")"
[ $code -eq 130 ] || fail "the warned run did not go on until interrupted (exit $code)"
[ -f "$dir/long/particles_00000.vtu" ] || fail "the warned run wrote no frame"
echo "ok: $warning"
