// Each world runs with its own options (ExecutionOptions: threads, SIMD path, memory budget),
// whatever else the process runs: two worlds with different settings in one process, stepped
// in turns or side by side from two threads, each give the results of their own run alone,
// and the caller's OpenMP thread count is left as it was.
#include <gtest/gtest.h>

#include <omp.h>

#include <string>
#include <thread>
#include <vector>

#include "buoy/scene.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sim/thread_count_scope.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

constexpr int kSteps = 25;

WorldDef small_dam() {
    return load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
}

ExecutionOptions options(int threads, const SimdChoice& simd) {
    ExecutionOptions o;
    o.threads = threads;
    o.simd = simd;
    return o;
}

struct Result {
    ParticleFloats x, y, z, vx, vy, vz;
    double time = 0.0;
    bool operator==(const Result&) const = default;
};

Result result_of(const Simulation& w) {
    const FluidState& f = w.fluid();
    return {f.x, f.y, f.z, f.vx, f.vy, f.vz, w.time()};
}

Result run_alone(const ExecutionOptions& o) {
    Simulation w(small_dam(), o);
    for (int i = 0; i < kSteps; ++i) w.step();
    return result_of(w);
}

// The last SIMD target (the narrowest) beside the best: another path whenever the CPU has two.
SimdChoice other_target() {
    return SimdChoice::on_target(simd_targets().back());
}

TEST(ExecutionOptions, TwoWorldsInTurnsEachGiveTheirOwnRunsResults) {
    const ExecutionOptions a = options(1, SimdChoice::scalar_loops());
    const ExecutionOptions b = options(2, SimdChoice::best());
    const ExecutionOptions c = options(3, other_target());
    const Result alone_a = run_alone(a), alone_b = run_alone(b), alone_c = run_alone(c);
    // The scalar loops and the SIMD path round differently: the choice is honoured.
    EXPECT_NE(alone_a.x, alone_b.x);
    const int caller_threads = omp_get_max_threads();
    Simulation wa(small_dam(), a), wb(small_dam(), b), wc(small_dam(), c);
    for (int i = 0; i < kSteps; ++i) wa.step(), wb.step(), wc.step();
    EXPECT_EQ(omp_get_max_threads(), caller_threads);
    EXPECT_TRUE(result_of(wa) == alone_a);
    EXPECT_TRUE(result_of(wb) == alone_b);
    EXPECT_TRUE(result_of(wc) == alone_c);
    EXPECT_EQ(wa.options().simd.name(), "scalar");
    EXPECT_EQ(wc.options().simd.name(), simd_target_name(simd_targets().back()));
}

TEST(ExecutionOptions, TwoWorldsSideBySideFromTwoThreadsEachGiveTheirOwnRunsResults) {
    const ExecutionOptions a = options(2, SimdChoice::scalar_loops());
    const ExecutionOptions b = options(1, other_target());
    const Result alone_a = run_alone(a), alone_b = run_alone(b);
    Result side_a, side_b;
    std::thread ta([&] { side_a = run_alone(a); });
    std::thread tb([&] { side_b = run_alone(b); });
    ta.join();
    tb.join();
    EXPECT_TRUE(side_a == alone_a);
    EXPECT_TRUE(side_b == alone_b);
}

// The thread count holds for the scope's parallel regions on the calling thread only.
TEST(ExecutionOptions, ThreadCountScopeIsTheCallersAndIsRestored) {
    const int before = omp_get_max_threads();
    {
        const ThreadCountScope scope(3);
        EXPECT_EQ(omp_get_max_threads(), 3);
        int team = 0;
#pragma omp parallel
        {
#pragma omp single
            team = omp_get_num_threads();
        }
        EXPECT_EQ(team, 3);
        int other = 0;
        std::thread([&] { other = omp_get_max_threads(); }).join();
        EXPECT_NE(other, 3) << "another thread saw this scope's count";
        const ThreadCountScope unchanged(0);
        EXPECT_EQ(omp_get_max_threads(), 3);
    }
    EXPECT_EQ(omp_get_max_threads(), before);
}

// The memory budget is the world's own: a scene that fits the machine is refused under a
// budget too small for it, with the budget named.
TEST(ExecutionOptions, MemoryBudgetRefusesASceneThatNeedsMore) {
    ExecutionOptions small;
    small.memory_budget_bytes = 1.0e5;
    try {
        Simulation w(small_dam(), small);
        FAIL() << "a 100 kB budget was accepted";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("memory budget of 97.7 KiB"), std::string::npos) << what;
        EXPECT_NE(what.find("solver.particle_spacing"), std::string::npos) << what;
    }
    ExecutionOptions ample;
    ample.memory_budget_bytes = 1.0e9;
    EXPECT_NO_THROW(Simulation(small_dam(), ample));
}

}  // namespace
}  // namespace buoy
