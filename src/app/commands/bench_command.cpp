#include "app/commands/bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <omp.h>
#include <nlohmann/json.hpp>

#include "app/commands/cache_line_handoff.hpp"
#include "app/commands/parallel_compute.hpp"
#include "app/commands/run_command.hpp"
#include "buoy/scene.hpp"
#include "io/progress.hpp"
#include "render/render_benchmark.hpp"
#include "render/render_error.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

std::string cpu_name() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One configuration's world (SIMD path and thread count, the world's own) and its timed
// repeats.
struct TimedRun {
    SimdChoice simd;
    int threads;
    std::optional<Simulation> world;
    RunStatistics before;
    double time_before = 0.0;
    std::vector<double> rates;

    // `counted()` after each step: the bench's progress.
    template <class Counted>
    void warm_up(const WorldDef& def, int steps, Counted&& counted) {
        world.emplace(def, command_execution_options(threads, simd));
        for (int i = 0; i < steps; ++i) world->step(), counted(*world);
        before = world->stats();
        time_before = world->time();
    }
    template <class Counted>
    void repeat(int steps, Counted&& counted) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < steps; ++i) world->step(), counted(*world);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(double(steps) / wall);
    }
    double measured_steps() const { return double(world->stats().steps - before.steps); }
    double ms(double StageSeconds::*stage) const {
        return 1e3 * (world->stats().stage_seconds.*stage - before.stage_seconds.*stage) /
               measured_steps();
    }
    nlohmann::ordered_json ms_per_stage() const {
        return {
            {"grid", ms(&StageSeconds::grid)},         {"density", ms(&StageSeconds::density)},
            {"pressure", ms(&StageSeconds::pressure)}, {"forces", ms(&StageSeconds::forces)},
            {"coupling", ms(&StageSeconds::coupling)}, {"integrate", ms(&StageSeconds::integrate)}};
    }
};

}  // namespace

WorldDef load_bench_scene(const BenchOptions& o) {
    WorldDef def;
    try {
        if (const auto json = builtin_scene_json(o.scene))
            def = parse_scene(*json, o.scene);
        else
            def = load_scene(o.scene);
        if (o.particles > 0) rescale_to_particles(def, o.particles);
        switch_solver_method(def, o.method);
        // The bench times the solver; a run's outputs (here the loads' momentum sums, two
        // passes over the fluid a step) are not part of it, like the frames it does not write.
        def.output.loads = false;
    } catch (const SceneError& e) {
        // A name that is no file may have meant a built-in scene: say which there are.
        const bool missing = std::string_view(e.what()).ends_with(": cannot open scene file");
        if (!missing) throw;
        throw SceneError(std::string(e.what()) +
                         " (nor a built-in scene: " + builtin_scene_names() + ")");
    }
    return def;
}

int bench_command(const BenchOptions& o) {
    WorldDef def;
    try {
        def = load_bench_scene(o);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "buoy: %s\n", e.what());
        return kExitBadInput;
    }
    const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
    const std::string simd_name = o.simd.name();

    // With --baseline the scalar loops, with --scaling the same SIMD path, on one thread, each
    // in a world of its own, their repeats taking turns with the measured ones: all see the VM
    // in the same moods.
    TimedRun run{o.simd, threads, {}, {}, 0.0, {}};
    struct Reference {
        const char* key;    // in the JSON
        const char* label;  // in the printout
        TimedRun run;
    };
    std::vector<Reference> references;
    if (o.baseline)
        references.push_back({"baseline", "baseline, 1 thread, scalar loops",
                              TimedRun{SimdChoice::scalar_loops(), 1, {}, {}, 0.0, {}}});
    if (o.scaling)
        references.push_back(
            {"one_thread", "the same on 1 thread", TimedRun{o.simd, 1, {}, {}, 0.0, {}}});
    // Progress over every run's steps, warm-ups included (a large --particles spends minutes
    // there); its drawing costs well under a microsecond per step.
    const Progress::Style style = Progress::detect(o.quiet);
    const double total_steps =
        double(references.size() + 1) * (double(o.warmup) + double(o.repeats) * double(o.steps));
    if (style != Progress::Style::Quiet) {
        const size_t runs = references.size() + 1;
        std::fprintf(stderr, "buoy bench: %s: %zu run%s of %d steps (%d of them warm-up)%s\n",
                     o.scene.c_str(), runs, runs == 1 ? "" : "s", o.warmup + o.repeats * o.steps,
                     o.warmup, runs == 1 ? "" : ", taking turns");
    }
    Progress progress(style, total_steps, Progress::Unit::Steps);
    long steps_done = 0;
    auto counted = [&](const Simulation& w) {
        ++steps_done;
        progress.update(double(steps_done), steps_done, w.fluid().size());
    };
    // What the machine lets `threads` threads do at once, before and after the repeats (the
    // project's VMs sometimes put both vCPUs on one core, and move them within minutes).
    // And how long a cache line takes from one core to another (the 2-thread step hands its
    // shares' edges across).
    const bool check_cores = threads > 1;
    const double compute_before = check_cores ? parallel_compute_ratio(threads) : 1.0;
    const double handoff_before = check_cores ? cache_line_handoff_ns() : 0.0;
    try {
        run.warm_up(def, o.warmup, counted);
        for (Reference& ref : references) ref.run.warm_up(def, o.warmup, counted);
        for (int r = 0; r < o.repeats; ++r) {
            for (Reference& ref : references) ref.run.repeat(o.steps, counted);
            run.repeat(o.steps, counted);
        }
        progress.finish(double(steps_done), steps_done, run.world->fluid().size());
        const double compute_after = check_cores ? parallel_compute_ratio(threads) : 1.0;
        const double handoff_after = check_cores ? cache_line_handoff_ns() : 0.0;
        std::optional<Simulation>& world = run.world;
        const std::vector<double>& rates = run.rates;
        const RunStatistics& before = run.before;
        const double time_before = run.time_before;
        const RunStatistics& after = world->stats();
        const double measured = run.measured_steps();
        const double sim_per_step = (world->time() - time_before) / measured;
        auto ms = [&](double StageSeconds::*stage) { return run.ms(stage); };
        const double steps_per_s = median(rates);
        const double evals = double(after.density_evaluations - before.density_evaluations);
        const double mean_neighbours =
            (after.sum_mean_neighbours - before.sum_mean_neighbours) / evals;
        const double mean_density_error =
            (after.sum_mean_density_error - before.sum_mean_density_error) / evals;
        const size_t fluid = world->fluid().size(), wall = world->boundary().size();
        const double bytes_per_particle = world->bytes_held() / double(fluid);

        nlohmann::ordered_json j;
        j["scene"] = o.scene;
        j["particles"] = fluid;
        j["boundary_particles"] = wall;
        j["threads"] = threads;
        j["simd"] = simd_name;
        const std::string cpu = cpu_name();
        j["cpu"] = cpu;
        j["steps_per_repeat"] = o.steps;
        j["repeats"] = o.repeats;
        j["steps_per_s"] = steps_per_s;
        j["steps_per_s_min"] = *std::min_element(rates.begin(), rates.end());
        j["steps_per_s_max"] = *std::max_element(rates.begin(), rates.end());
        j["ms_per_stage"] = run.ms_per_stage();
        j["mean_neighbours"] = mean_neighbours;
        j["mean_density_error"] = mean_density_error;
        j["sim_seconds_per_wall_second"] = steps_per_s * sim_per_step;
        j["bytes_per_particle"] = bytes_per_particle;
        // (-1: the check could not start its threads.)
        if (check_cores) {
            j["parallel_compute"] = {
                {"threads", threads}, {"before", compute_before}, {"after", compute_after}};
            j["cache_line_handoff_ns"] = {{"before", handoff_before}, {"after", handoff_after}};
        }
        j["method"] = def.solver.method;
        j["mean_time_step"] = sim_per_step;
        if (def.solver.is_dfsph()) {
            j["density_iterations_per_step"] =
                double(after.density_iterations - before.density_iterations) / measured;
            j["divergence_iterations_per_step"] =
                double(after.divergence_iterations - before.divergence_iterations) / measured;
            j["pairs_per_particle"] = double(world->dfsph().pairs.pairs()) / double(fluid);
        }
        // Each reference's figures, and the speed-up over it: the median of the paired repeats'
        // ratios.
        std::vector<double> speedups;
        for (const Reference& ref : references) {
            std::vector<double> ratios;
            for (size_t r = 0; r < rates.size(); ++r) ratios.push_back(rates[r] / ref.run.rates[r]);
            speedups.push_back(median(ratios));
            const std::vector<double>& b = ref.run.rates;
            j[ref.key] = {{"simd", ref.run.simd.name()},
                          {"threads", ref.run.threads},
                          {"steps_per_s", median(b)},
                          {"steps_per_s_min", *std::min_element(b.begin(), b.end())},
                          {"steps_per_s_max", *std::max_element(b.begin(), b.end())},
                          {"ms_per_stage", ref.run.ms_per_stage()}};
            j[std::string("speedup_over_") + ref.key] = speedups.back();
        }
        std::optional<RenderTiming> render;
        if (o.render_width > 0) {
            try {
                render = time_rendering(*world, o.render_width, o.render_height, 10);
            } catch (const RenderError& e) {
                std::fprintf(stderr, "buoy bench: --render: %s\n", e.what());
                return kExitFailure;
            }
            j["render"] = {{"width", o.render_width},
                           {"height", o.render_height},
                           {"renderer", render->renderer},
                           {"ms_per_frame", render->median_ms}};
        }
        if (o.json) {
            std::printf("%s\n", j.dump().c_str());
            return kExitOk;
        }
        std::printf("buoy bench: %s, %zu fluid + %zu wall particles, %d threads, SIMD %s, %s\n",
                    o.scene.c_str(), fluid, wall, threads, simd_name.c_str(), cpu.c_str());
        std::printf("  steps/s: %.1f (median of %d x %d steps; min %.1f, max %.1f)\n", steps_per_s,
                    o.repeats, o.steps, double(j["steps_per_s_min"]), double(j["steps_per_s_max"]));
        std::printf(
            "  ms per step: grid %.2f, density %.2f, pressure %.2f, forces %.2f, "
            "coupling %.2f, integrate %.2f\n",
            ms(&StageSeconds::grid), ms(&StageSeconds::density), ms(&StageSeconds::pressure),
            ms(&StageSeconds::forces), ms(&StageSeconds::coupling), ms(&StageSeconds::integrate));
        std::printf(
            "  mean neighbours %.1f, mean density error %.4f %%, %.4f simulated s per wall s, "
            "%.0f bytes per particle\n",
            mean_neighbours, 100.0 * mean_density_error, steps_per_s * sim_per_step,
            bytes_per_particle);
        if (check_cores && compute_before > 0.0 && compute_after > 0.0)
            std::printf(
                "  this machine: %d threads do %.2f times the arithmetic of one before the "
                "repeats, %.2f after (%d where each has a core of its own)\n",
                threads, compute_before, compute_after, threads);
        else if (check_cores)
            std::printf("  this machine: could not start %d threads of its own to check it\n",
                        threads);
        if (check_cores && handoff_before > 0.0 && handoff_after > 0.0)
            std::printf(
                "  between two threads a written cache line takes %.0f ns to arrive before the "
                "repeats, %.0f after (the speed-up falls as this grows)\n",
                handoff_before, handoff_after);
        for (size_t k = 0; k < references.size(); ++k) {
            const nlohmann::ordered_json& r = j[references[k].key];
            std::printf(
                "  %s, repeats taking turns with these: %.1f steps/s (median; min %.1f, max "
                "%.1f); this run is %.2f times as fast (median of the paired repeats)\n",
                references[k].label, double(r["steps_per_s"]), double(r["steps_per_s_min"]),
                double(r["steps_per_s_max"]), speedups[k]);
        }
        if (def.solver.is_dfsph())
            std::printf(
                "  dfsph: mean dt %.2f ms, %.1f density and %.1f divergence iterations per step, "
                "%.1f fluid pairs per particle\n",
                1e3 * sim_per_step, double(j["density_iterations_per_step"]),
                double(j["divergence_iterations_per_step"]), double(j["pairs_per_particle"]));
        if (render) {
            std::printf("  render %dx%d on %s: median ms per frame:", o.render_width,
                        o.render_height, render->renderer.c_str());
            for (const auto& [view, ms] : render->median_ms)
                std::printf(" %s %.1f", view.c_str(), ms);
            std::printf("\n");
        }
    } catch (const SceneError& e) {
        std::fprintf(stderr, "buoy: %s\n", e.what());
        return kExitBadInput;
    } catch (const SimulationError& e) {
        // Ends the bar's line first, so that the error does not land on it.
        progress.finish(double(steps_done), steps_done, run.world ? run.world->fluid().size() : 0);
        std::fprintf(stderr, "buoy: error: %s\n", e.what());
        return kExitBlewUp;
    }
    return kExitOk;
}

}  // namespace buoy
