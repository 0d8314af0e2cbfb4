#include "app/commands/distributed_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <omp.h>
#include <nlohmann/json.hpp>

#include "app/commands/mpi_start.hpp"
#include "app/commands/run_command.hpp"
#include "sim/simulation.hpp"

#ifdef BUOY_WITH_MPI
#include "parallel/halo_exchange.hpp"
#endif

namespace buoy {

#ifndef BUOY_WITH_MPI

int distributed_bench_command(const BenchOptions&, const MpiLaunch& launch, int*, char***) {
    return report_built_without_mpi(launch);
}

#else

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class T>
std::vector<T> gathered(MPI_Comm comm, T value, MPI_Datatype type, int size) {
    std::vector<T> all(static_cast<size_t>(size));
    MPI_Allgather(&value, 1, type, all.data(), 1, type, comm);
    return all;
}

}  // namespace

int distributed_bench_command(const BenchOptions& o, const MpiLaunch& launch, int* argc,
                              char*** argv) {
    std::optional<MpiProcesses> processes;
    if (!start_mpi_or_report(launch, argc, argv, processes)) return kExitFailure;
    const MPI_Comm comm = processes->comm();
    const int rank = processes->rank(), size = processes->size();
    auto bad_input = [&](const std::string& message) {
        if (rank == 0) std::fprintf(stderr, "buoy: %s\n", message.c_str());
        return int(kExitBadInput);
    };
    if (o.baseline || o.scaling || o.render_width > 0)
        return bad_input("--baseline, --scaling and --render do not yet run split over processes");
    WorldDef def;
    try {
        def = load_bench_scene(o);
    } catch (const SceneError& e) {
        return bad_input(e.what());
    }
    const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
    std::optional<Simulation> world;
    std::optional<HaloExchange> exchange;
    try {
        // Each process makes only its share of the fluid (ExecutionOptions::parts).
        ExecutionOptions execution = command_execution_options(threads, o.simd);
        execution.part = processes->rank(), execution.parts = processes->size();
        // The machine's memory is shared by the processes that run on it.
        *execution.memory_budget_bytes /= double(processes->on_this_machine());
        world.emplace(def, execution);
        exchange.emplace(
            *processes, world->params().kernel.h,
            ExchangeOptions{def.parallel.rebalance_imbalance, def.parallel.rebalance_interval});
        world->set_exchange(&*exchange);
    } catch (const SceneError& e) {
        return bad_input(e.what());
    }
    try {
        if (rank == 0 && !o.quiet)
            std::fprintf(stderr, "buoy bench: %s on %d processes: %d steps (%d of them warm-up)\n",
                         o.scene.c_str(), size, o.warmup + o.repeats * o.steps, o.warmup);
        for (int i = 0; i < o.warmup; ++i) world->step();
        const ExchangeStatistics before = exchange->stats();
        const long steps_before = world->stats().steps;
        const StageSeconds stages_before = world->stats().stage_seconds;
        std::vector<double> rates;
        for (int r = 0; r < o.repeats; ++r) {
            MPI_Barrier(comm);
            const auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < o.steps; ++i) world->step();
            MPI_Barrier(comm);
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            rates.push_back(double(o.steps) / wall);
            if (rank == 0 && !o.quiet)
                std::fprintf(stderr, "buoy bench: repeat %d of %d: %.1f steps/s\n", r + 1,
                             o.repeats, rates.back());
        }
        const ExchangeStatistics& after = exchange->stats();
        const double steps = double(world->stats().steps - steps_before);
        const double exchanges = std::max(1.0, double(after.exchanges - before.exchanges));
        // Per process: the particles it owns, the ghosts it held at the last step, the bytes
        // it sent and the seconds it waited in MPI per step.
        world->refresh();  // the ghosts of the next step are there now
        const size_t held = world->fluid().size();
        const long owned = long(world->owned_particles());
        const auto owned_all = gathered(comm, owned, MPI_LONG, size);
        const auto ghosts_all = gathered(comm, long(held) - owned, MPI_LONG, size);
        const auto bytes_all =
            gathered(comm, (after.bytes_sent - before.bytes_sent) / exchanges, MPI_DOUBLE, size);
        const auto wait_all = gathered(
            comm, (after.seconds_waiting - before.seconds_waiting) / steps, MPI_DOUBLE, size);
        // A process's bytes, counted as one process's bench counts them: its fluid arrays
        // (ghosts included), the walls it holds (those near its region), the cells of its
        // window of the grid and the exchange's buffers.
        const double process_bytes = world->bytes_held();
        const auto process_bytes_all = gathered(comm, process_bytes, MPI_DOUBLE, size);
        if (rank != 0) return kExitOk;
        long particles = 0, ghosts = 0;
        double bytes = 0.0, memory = 0.0, most_waiting = 0.0;
        for (int q = 0; q < size; ++q) {
            particles += owned_all[size_t(q)], ghosts += ghosts_all[size_t(q)];
            bytes += bytes_all[size_t(q)], memory += process_bytes_all[size_t(q)];
            most_waiting = std::max(most_waiting, wait_all[size_t(q)]);
        }
        const double steps_per_s = median(rates);
        nlohmann::ordered_json j;
        j["scene"] = o.scene;
        j["particles"] = particles;
        j["processes"] = size;
        j["threads"] = threads;
        j["simd"] = o.simd.name();
        j["method"] = def.solver.method;
        j["steps_per_repeat"] = o.steps;
        j["repeats"] = o.repeats;
        j["steps_per_s"] = steps_per_s;
        j["steps_per_s_min"] = *std::min_element(rates.begin(), rates.end());
        j["steps_per_s_max"] = *std::max_element(rates.begin(), rates.end());
        j["particles_per_process"] = owned_all;
        j["halo_particles"] = ghosts;
        j["halo_fraction"] = particles > 0 ? double(ghosts) / double(particles) : 0.0;
        j["bytes_sent_per_step"] = bytes;
        j["largest_share_waiting"] = most_waiting * steps_per_s;
        j["bytes_per_particle"] = particles > 0 ? memory / double(particles) : 0.0;
        j["rebalances"] = after.rebalances;
        // Rank 0's stages (the exchange is in the grid's, the re-sort's).
        const StageSeconds& t = world->stats().stage_seconds;
        auto ms = [&](double StageSeconds::*stage) {
            return 1e3 * (t.*stage - stages_before.*stage) / steps;
        };
        j["ms_per_stage"] = {
            {"grid", ms(&StageSeconds::grid)},         {"density", ms(&StageSeconds::density)},
            {"pressure", ms(&StageSeconds::pressure)}, {"forces", ms(&StageSeconds::forces)},
            {"coupling", ms(&StageSeconds::coupling)}, {"integrate", ms(&StageSeconds::integrate)}};
        if (o.json) {
            std::printf("%s\n", j.dump().c_str());
            return kExitOk;
        }
        std::printf(
            "buoy bench: %s, %ld fluid particles on %d processes x %d threads, SIMD %s, "
            "%s\n",
            o.scene.c_str(), particles, size, threads, o.simd.name().c_str(),
            def.solver.method.c_str());
        std::printf("  steps/s: %.1f (median of %d x %d steps; min %.1f, max %.1f)\n", steps_per_s,
                    o.repeats, o.steps, double(j["steps_per_s_min"]), double(j["steps_per_s_max"]));
        std::printf(
            "  halo: %ld ghost particles (%.1f %% of the fluid), %.0f bytes sent per step; "
            "waiting for messages: up to %.1f %% of a step\n",
            ghosts, 100.0 * double(j["halo_fraction"]), bytes,
            100.0 * double(j["largest_share_waiting"]));
        std::printf(
            "  memory: %.0f bytes per particle, halos, walls and every process's grid "
            "included\n",
            double(j["bytes_per_particle"]));
        std::printf(
            "  rank 0's ms per step: grid and exchange %.2f, density %.2f, forces %.2f, "
            "coupling %.2f, integrate %.2f\n",
            ms(&StageSeconds::grid), ms(&StageSeconds::density), ms(&StageSeconds::forces),
            ms(&StageSeconds::coupling), ms(&StageSeconds::integrate));
        return kExitOk;
    } catch (const SimulationError& e) {
        if (rank == 0) std::fprintf(stderr, "buoy: error: %s\n", e.what());
        return kExitBlewUp;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "buoy: process %d: %s\n", rank, e.what());
        MPI_Abort(comm, kExitFailure);
        return kExitFailure;
    }
}

#endif

}  // namespace buoy
