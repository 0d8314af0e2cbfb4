#!/usr/bin/env bash
# buoy bench: the JSON object has the documented keys with sane values; --particles rescales;
# a missing scene is exit 2.
set -u
buoy=$1 python=$2
out=$("$buoy" bench --particles 3000 --steps 5 --warmup 2 --repeats 2 --threads 2 --json) || { echo "FAIL: exit $?"; exit 1; }
"$python" - "$out" <<'PY' || exit 1
import json, sys
j = json.loads(sys.argv[1])
need = ["steps_per_s", "particles", "threads", "simd", "mean_neighbours", "ms_per_stage",
        "sim_seconds_per_wall_second", "mean_density_error", "bytes_per_particle"]
missing = [k for k in need if k not in j]
assert not missing, f"missing keys {missing}"
assert set(j["ms_per_stage"]) >= {"grid", "density", "pressure", "forces", "coupling", "integrate"}
assert j["steps_per_s"] > 0 and j["sim_seconds_per_wall_second"] > 0, j
assert 2400 <= j["particles"] <= 3600, f"--particles 3000 gave {j['particles']}"
assert j["threads"] == 2 and 15 < j["mean_neighbours"] < 40, j
assert 0 < j["bytes_per_particle"] < 400, j
c = j["parallel_compute"]
# (No range: ctest runs another test beside this one, and with other processes on the CPUs
# new threads can be favoured over old ones; the confined check below has its range.)
assert c["threads"] == 2 and all(c[k] > 0 for k in ("before", "after")), c
h = j["cache_line_handoff_ns"]
assert all(h[k] > 0 for k in ("before", "after")), h
print(f"ok: {j['particles']} particles, {j['steps_per_s']:.0f} steps/s, {j['mean_neighbours']:.1f} neighbours, "
      f"2 threads do {c['before']:.2f} and {c['after']:.2f} x one thread's arithmetic, "
      f"a cache line crosses in {h['before']:.0f} and {h['after']:.0f} ns")
PY
# The machine check sees two threads confined to one CPU take turns: about 1 x one thread's
# arithmetic, not 2 (1.33 if another test's thread kept running on that CPU throughout); a
# cache line between them waits for the scheduler (each side spins about 2048 pauses before
# it yields: microseconds, against 50 to 250 ns between cores); no check at all on 1 thread.
if command -v taskset >/dev/null; then
    one_cpu=$(taskset -c 0 "$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --threads 2 --json) || { echo "FAIL: taskset -c 0: exit $?"; exit 1; }
    "$python" - "$one_cpu" <<'PY' || exit 1
import json, sys
c = json.loads(sys.argv[1])["parallel_compute"]
# The lower of the two: another process on that CPU can slow one check's lone thread more
# than its pair (seen once in six under two busy loops: 1.63).
assert 0.6 < min(c["before"], c["after"]) < 1.5, f"2 threads on one CPU: {c}"
h = json.loads(sys.argv[1])["cache_line_handoff_ns"]
assert min(h["before"], h["after"]) > 1000, f"2 threads on one CPU: a cache line in {h} ns"
print(f"ok: 2 threads on one CPU do {c['before']:.2f} and {c['after']:.2f} x one thread's arithmetic, "
      f"a cache line between them {h['before']:.0f} and {h['after']:.0f} ns")
PY
fi
single=$("$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --threads 1 --json)
"$python" -c 'import json,sys; j=json.loads(sys.argv[1]); assert "parallel_compute" not in j and "cache_line_handoff_ns" not in j, j' "$single" || { echo "FAIL: a machine check on 1 thread"; exit 1; }
# --baseline: the single-thread scalar loops timed in the same run, reported beside the run's
# own figures, which keep their own SIMD target and thread count.
based=$("$buoy" bench --particles 1000 --steps 3 --warmup 1 --repeats 3 --threads 2 --baseline --json) || { echo "FAIL: --baseline: exit $?"; exit 1; }
"$python" - "$based" <<'PY' || exit 1
import json, sys
j = json.loads(sys.argv[1])
b = j["baseline"]
assert b["simd"] == "scalar" and b["threads"] == 1, b
assert b["steps_per_s_min"] <= b["steps_per_s"] <= b["steps_per_s_max"] and b["steps_per_s"] > 0, b
assert set(b["ms_per_stage"]) == set(j["ms_per_stage"]) and b["ms_per_stage"]["forces"] > 0, b
assert j["speedup_over_baseline"] > 0, j
assert j["simd"] != "scalar" and j["threads"] == 2, j
print(f"ok: baseline {b['steps_per_s']:.0f} steps/s, this run {j['speedup_over_baseline']:.2f} x that")
PY
line=$("$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --baseline | grep -c "baseline, 1 thread, scalar loops")
[ "$line" = 1 ] || { echo "FAIL: --baseline printed no baseline line"; exit 1; }
# --scaling: the same SIMD path on 1 thread in the same run.
scaled=$("$buoy" bench --particles 1000 --steps 3 --warmup 1 --repeats 3 --threads 2 --scaling --json) || { echo "FAIL: --scaling: exit $?"; exit 1; }
"$python" - "$scaled" <<'PY' || exit 1
import json, sys
j = json.loads(sys.argv[1])
o = j["one_thread"]
assert o["simd"] == j["simd"] != "scalar" and o["threads"] == 1 and j["threads"] == 2, (o, j["simd"])
assert o["steps_per_s"] > 0 and j["speedup_over_one_thread"] > 0 and "baseline" not in j, j
print(f"ok: 1 thread {o['steps_per_s']:.0f} steps/s, 2 threads {j['speedup_over_one_thread']:.2f} x that")
PY
# Progress on stderr: plain lines in a log, up to 100 % of every run's steps (warm-ups and
# the baseline's included); nothing with --quiet.
log=$("$buoy" bench --particles 1000 --steps 5 --warmup 2 --repeats 2 --baseline 2>&1 >/dev/null)
grep -q "^buoy bench: seed20k: 2 runs of 12 steps (2 of them warm-up), taking turns$" <<<"$log" || { echo "FAIL: no bench header on stderr: $log"; exit 1; }
grep -q "^buoy: 100%  24/24 steps .*ETA" <<<"$log" || { echo "FAIL: bench progress does not reach 24/24 steps: $log"; exit 1; }
quiet=$("$buoy" bench --particles 1000 --steps 5 --warmup 2 --repeats 2 --quiet 2>&1 >/dev/null)
[ -z "$quiet" ] || { echo "FAIL: bench --quiet printed: $quiet"; exit 1; }
echo "ok: bench progress in a log, silence with --quiet"
err=$("$buoy" bench --scene no/such.json 2>&1 >/dev/null)
code=$?
[ $code -eq 2 ] && grep -q "no/such.json: cannot open scene file (nor a built-in scene: seed20k)" <<<"$err" || { echo "FAIL: missing scene: exit $code, '$err'"; exit 1; }

# --simd: the scalar reference by name, the default is a SIMD target, a bad value is exit 2
# with the accepted values named (from the option or from BUOY_SIMD).
simd_of() { "$python" -c 'import json,sys; print(json.loads(sys.argv[1])["simd"])' "$1"; }
scalar=$("$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --simd scalar --json) || { echo "FAIL: --simd scalar: exit $?"; exit 1; }
[ "$(simd_of "$scalar")" = scalar ] || { echo "FAIL: --simd scalar reported '$(simd_of "$scalar")'"; exit 1; }
best=$(simd_of "$out")
[ -n "$best" ] && [ "$best" != scalar ] || { echo "FAIL: default SIMD is '$best'"; exit 1; }
env_scalar=$(BUOY_SIMD=scalar "$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --json)
[ "$(simd_of "$env_scalar")" = scalar ] || { echo "FAIL: BUOY_SIMD=scalar ignored"; exit 1; }
for bad in "--simd avx9000" "BUOY_SIMD"; do
    if [ "$bad" = BUOY_SIMD ]; then
        err=$(BUOY_SIMD=avx9000 "$buoy" bench --steps 1 2>&1 >/dev/null); code=$?; key=BUOY_SIMD
    else
        err=$("$buoy" bench $bad --steps 1 2>&1 >/dev/null); code=$?; key=--simd
    fi
    [ $code -eq 2 ] && grep -qF -- "$key: 'avx9000' is not one of: scalar, auto, $best" <<<"$err" \
        || { echo "FAIL: $bad: exit $code, '$err'"; exit 1; }
done
echo "ok: SIMD $best by default; scalar by --simd and BUOY_SIMD; bad values rejected"

# --render WxH: the renderer's median ms per frame, per view, on Mesa's offscreen context; a
# malformed size is exit 2.
# (Mesa's driver keeps a few allocations to the end and unloads itself at eglTerminate, so
# LeakSanitizer, in the sanitizer build, reports them against frames nothing can suppress: no
# leak check for this one command.)
rendered=$(ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$buoy" bench --particles 1000 --steps 2 --warmup 1 --repeats 1 --render 160x120 --json) || { echo "FAIL: --render: exit $?"; exit 1; }
"$python" - "$rendered" <<'PY' || exit 1
import json, sys
r = json.loads(sys.argv[1])["render"]
assert r["width"] == 160 and r["height"] == 120 and r["renderer"], r
assert set(r["ms_per_frame"]) == {"full", "full_half_res_surface", "speed"} and all(v > 0 for v in r["ms_per_frame"].values()), r
print(f"ok: render {r['ms_per_frame']} on {r['renderer']}")
PY
err=$("$buoy" bench --steps 1 --render 100 2>&1 >/dev/null); code=$?
[ $code -eq 2 ] && grep -qF -- "--render: '100'" <<<"$err" || { echo "FAIL: --render 100: exit $code, '$err'"; exit 1; }
