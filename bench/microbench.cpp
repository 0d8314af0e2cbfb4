// Microbenchmarks on seed20k: the grid build (counting sort), and one density pass and one
// force pass, scalar and SIMD; the surface-tension passes; DFSPH's solver passes over the
// step's pairs at three sizes.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>

#include "scene/builtin_scenes.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/dfsph_stages.hpp"
#include "sph/simd/simd_mode.hpp"
#include "sph/surface_tension.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {
namespace {

Simulation& dam_break() {
    static Simulation world(parse_scene(*builtin_scene_json("seed20k"), "seed20k"));
    static bool settled = [] {
        for (int i = 0; i < 200; ++i) world.step();  // a moving, partly disordered state
        world.refresh();
        return true;
    }();
    (void)settled;
    return world;
}

void BM_GridSort(benchmark::State& state) {
    const Simulation& w = dam_break();
    const FluidState& f = w.fluid();
    SortPlan plan;
    CellRanges cells;
    for (auto _ : state) {
        plan_cell_sort(w.grid(), f.x, f.y, f.z, plan, cells, w.params().simd);
        benchmark::DoNotOptimize(plan.new_to_old.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(f.size()));
}
BENCHMARK(BM_GridSort)->Unit(benchmark::kMicrosecond);

// Argument 0: the scalar reference, 1: the SIMD path on the best target (--simd auto).
FluidParams selected(const benchmark::State& state, const FluidParams& params) {
    FluidParams p = params;
    p.simd = state.range(0) == 0 ? SimdChoice::scalar_loops() : SimdChoice::best();
    return p;
}

void BM_DensityPass(benchmark::State& state) {
    Simulation& w = dam_break();
    FluidState fluid = w.fluid();  // a copy to write into
    const NeighbourSets sets = w.neighbour_sets();
    const FluidParams params = selected(state, w.params());
    for (auto _ : state) {
        benchmark::DoNotOptimize(compute_density(sets, params, fluid));
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(fluid.size()));
    state.SetLabel(params.simd.name());
}
BENCHMARK(BM_DensityPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ForcesPass(benchmark::State& state) {
    Simulation& w = dam_break();
    FluidState fluid = w.fluid();
    const NeighbourSets sets = w.neighbour_sets();
    const FluidParams params = selected(state, w.params());
    for (auto _ : state) {
        compute_accelerations(sets, params, fluid);
        benchmark::DoNotOptimize(fluid.ax.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(fluid.size()));
    state.SetLabel(params.simd.name());
}
BENCHMARK(BM_ForcesPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The surface-tension passes on seed20k's state, one call of each a step runs: CSF's colour
// gradient with its band and normals, CSF's curvature and force, Akinci's colour gradient
// over the fluid, Akinci's cohesion, curvature and adhesion (gamma 1, beta 1).
// Argument 0: scalar, 1: SIMD (as selected); the pass: range(1).
void BM_SurfaceTensionPass(benchmark::State& state) {
    Simulation& w = dam_break();
    FluidState fluid = w.fluid();
    const NeighbourSets sets = w.neighbour_sets();
    FluidParams params = selected(state, w.params());
    params.surface_tension = state.range(1) < 2 ? 0.0728f : 1.0f;
    params.adhesion = 1.0f;
    SurfaceNormals normals;
    compute_surface_normals(sets, params, fluid, normals);
    SurfaceNormals colour;
    compute_colour_gradients(sets, params, fluid, colour);
    const std::vector<float> body_adhesion;
    static const char* const names[] = {"csf normals", "csf forces", "akinci colour",
                                        "akinci forces"};
    for (auto _ : state) {
        switch (state.range(1)) {
            case 0:
                compute_surface_normals(sets, params, fluid, normals);
                break;
            case 1:
                add_csf_accelerations(sets, params, normals, fluid);
                break;
            case 2:
                compute_colour_gradients(sets, params, fluid, colour);
                break;
            default:
                add_akinci_accelerations(sets, params, body_adhesion, colour, fluid);
        }
        benchmark::DoNotOptimize(fluid.ax.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(fluid.size()));
    char label[96];
    std::snprintf(label, sizeof label, "%s, %s, band %zu of %zu", names[state.range(1)],
                  params.simd.name().c_str(), normals.band.size(), fluid.size());
    state.SetLabel(label);
}
BENCHMARK(BM_SurfaceTensionPass)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMicrosecond);

// seed20k under DFSPH, rescaled to about `particles` fluid particles, after 20 steps.
Simulation& dfsph_dam_break(long particles) {
    static std::map<long, std::unique_ptr<Simulation>> worlds;
    std::unique_ptr<Simulation>& w = worlds[particles];
    if (!w) {
        WorldDef def = parse_scene(*builtin_scene_json("seed20k"), "seed20k");
        rescale_to_particles(def, particles);
        switch_solver_method(def, "dfsph");  // as `buoy bench --method dfsph`
        w = std::make_unique<Simulation>(def);
        for (int i = 0; i < 20; ++i) w->step();
        w->refresh();
    }
    return *w;
}

// One density-solve iteration on the step's pairs: two density-rate passes (the error before
// and after) and one impulse pass, SIMD path. Items are fluid pairs times passes, so the
// rate's inverse is the time per pair and pass (the iteration's loops over particles and the
// walls' own pairs included). The pairs take 16 bytes each: at 1,000 particles they fit in a
// core's L2 cache, at 20,000 (8 MB) in L3, at 200,000 (88 MB) they stream from memory. Where
// the time per pair grows with the size, the passes wait for their pairs.
void BM_DfsphPairPasses(benchmark::State& state) {
    Simulation& w = dfsph_dam_break(long(state.range(0)));
    const NeighbourSets sets = w.neighbour_sets();
    const FluidParams& params = w.params();
    FluidState fluid = w.fluid();
    DfsphState solver;
    solver.pressure_walls = true;
    solver.alpha_cap = solver.walls.alpha_cap = kAlphaCapFactor * lattice_alpha(params);
    compute_density_and_factor(sets, params, fluid, solver, &w.wall_share());
    DfsphDef one_iteration;
    one_iteration.min_iterations = one_iteration.max_iterations = 1;
    one_iteration.warm_start = false;
    for (auto _ : state) {
        benchmark::DoNotOptimize(solve_density(params, 0.001f, one_iteration, fluid, solver));
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * 3 * int64_t(solver.pairs.pairs()));
    char label[96];
    std::snprintf(label, sizeof label, "%zu particles, %.1f MB of pairs", fluid.size(),
                  1e-6 * double(solver.pairs.pairs() * PairGradients::Block::kGradientFloats *
                                sizeof(float)));
    state.SetLabel(label);
}
BENCHMARK(BM_DfsphPairPasses)->Arg(1000)->Arg(20000)->Arg(200000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace buoy

BENCHMARK_MAIN();
