#pragma once
#include <string>

#include "buoy/scene.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

struct BenchOptions {
    std::string scene = "seed20k";  // a built-in scene's name or a scene file
    long particles = 0;             // 0: the scene's own resolution
    int steps = 200;                // per repeat
    int warmup = 50;
    int repeats = 5;
    int threads = 0;                       // 0: all cores (OpenMP's default)
    SimdChoice simd = SimdChoice::best();  // --simd
    std::string method;                    // empty: the scene's; "wcsph" or "dfsph"
    bool json = false;
    bool quiet = false;  // no progress on stderr
    // Also time the single-thread scalar loops (the reference) in the same run, their repeats
    // taking turns with the measured ones, and report the speed-up.
    bool baseline = false;
    // Also time the same SIMD path on 1 thread in the same run: the thread scaling.
    bool scaling = false;
    // --render WxH: also time the renderer offscreen on the last state (0: not).
    int render_width = 0, render_height = 0;
};

// The bench's scene: a built-in one by name or a file, at --particles, with --method, without
// the loads' sums. Throws SceneError (naming the built-in scenes where no file is there).
WorldDef load_bench_scene(const BenchOptions& options);

// Runs the scene for warm-up steps, then `repeats` timed runs of `steps` steps; prints the
// median steps/s, ms per stage, neighbours, density error and the machine. Exit 2 on bad input.
int bench_command(const BenchOptions& options);

}  // namespace buoy
