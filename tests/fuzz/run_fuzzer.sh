#!/usr/bin/env bash
# Runs one libFuzzer target (buoy_scene_fuzzer, buoy_world_fuzzer, buoy_mesh_fuzzer) over its
# corpus and then the inputs its options ask for, from a fixed seed. Exits non-zero, printing
# the input in base64, when an input crashes it or a sanitizer reports. The corpus:
# tests/fuzz/corpus/<target>/, and for the scene fuzzer also the inputs the fuzzers once
# crashed on (tests/fuzz/regressions/) and every scene of the repository. New inputs go to a
# temporary folder, or to BUOY_FUZZ_NEW when set (make fuzz keeps them there); the committed
# corpus is not changed. It runs in scenes/, where mesh bodies' OBJ paths resolve.
# Usage: run_fuzzer.sh FUZZER [LIBFUZZER-OPTION...]
set -u
fuzzer=$(realpath "$1")
shift
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
[ -x "$fuzzer" ] || { echo "FAIL: no fuzzer at $fuzzer (configure with CXX=clang++ -DBUOY_FUZZ=ON)"; exit 1; }
name=$(basename "$fuzzer" | sed 's/^buoy_//; s/_fuzzer$//')
corpus=("$here/corpus/$name")
[ "$name" = scene ] && corpus+=("$here/regressions" "$repo/scenes" "$repo/tests/scenes")
for folder in "${corpus[@]}"; do
    [ -d "$folder" ] && [ -n "$(ls -A "$folder")" ] ||
        { echo "FAIL: corpus folder $folder is missing or empty"; exit 1; }
done
options=()
[ -f "$here/$name.dict" ] && options+=("-dict=$here/$name.dict")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
new=${BUOY_FUZZ_NEW:-$work/new}
mkdir -p "$new"
cd "$repo/scenes"
"$fuzzer" -seed=1 -timeout=60 -rss_limit_mb=4096 -max_len=131072 -print_final_stats=1 \
    -artifact_prefix="$work/" "${options[@]}" "$@" "$new" "${corpus[@]}" > "$work/log" 2>&1
code=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log")
if [ $code -ne 0 ]; then
    tail -n 60 "$work/log"
    for input in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
        [ -f "$input" ] || continue
        echo "FAIL: $name: $(basename "$input") ($(wc -c < "$input") bytes), in base64:"
        head -c 20000 "$input" | base64
    done
    echo "FAIL: $name fuzzer exited $code after ${runs:-?} inputs; reproduce with $fuzzer FILE"
    exit 1
fi
echo "ok: $name fuzzer: ${runs:-?} inputs, no crash"
