// Microbenchmarks on seed20k: the grid build (counting sort), and one density pass and one
// force pass, scalar and SIMD.
#include <benchmark/benchmark.h>

#include "scene/builtin_scenes.hpp"
#include "scene/scene_loader.hpp"
#include "sim/world.hpp"
#include "sph/simd/simd_mode.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {
namespace {

World& dam_break() {
    static World world(parse_scene(*builtin_scene_json("seed20k"), "seed20k"));
    static bool settled = [] {
        for (int i = 0; i < 200; ++i) world.step();  // a moving, partly disordered state
        world.refresh();
        return true;
    }();
    (void)settled;
    return world;
}

void BM_GridSort(benchmark::State& state) {
    const World& w = dam_break();
    const FluidState& f = w.fluid();
    SortPlan plan;
    CellRanges cells;
    for (auto _ : state) {
        plan_cell_sort(w.grid(), f.x, f.y, f.z, plan, cells);
        benchmark::DoNotOptimize(plan.new_to_old.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(f.size()));
}
BENCHMARK(BM_GridSort)->Unit(benchmark::kMicrosecond);

// Argument 0: the scalar reference, 1: the SIMD path on the best target (--simd auto).
void select(const benchmark::State& state) {
    set_simd_mode(state.range(0) == 0 ? SimdMode::Scalar : SimdMode::Auto);
}

void BM_DensityPass(benchmark::State& state) {
    World& w = dam_break();
    FluidState fluid = w.fluid();  // a copy to write into
    const NeighbourSets sets = w.neighbour_sets();
    select(state);
    for (auto _ : state) {
        benchmark::DoNotOptimize(compute_density(sets, w.params(), fluid));
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(fluid.size()));
    state.SetLabel(active_simd_name());
}
BENCHMARK(BM_DensityPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ForcesPass(benchmark::State& state) {
    World& w = dam_break();
    FluidState fluid = w.fluid();
    const NeighbourSets sets = w.neighbour_sets();
    select(state);
    for (auto _ : state) {
        compute_accelerations(sets, w.params(), fluid);
        benchmark::DoNotOptimize(fluid.ax.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(fluid.size()));
    state.SetLabel(active_simd_name());
}
BENCHMARK(BM_ForcesPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace buoy

BENCHMARK_MAIN();
