#include "app/commands/run_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <omp.h>
#include <nlohmann/json.hpp>

#include "app/commands/frame_records.hpp"
#include "app/commands/interrupts.hpp"
#include "bodies/equilibrium.hpp"
#include "boundary/container_surface.hpp"
#include "boundary/tank_motion.hpp"
#include "buoy/scene.hpp"
#include "buoy/world.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "io/disk_space.hpp"
#include "io/frame_files.hpp"
#include "io/probe_means.hpp"
#include "io/progress.hpp"
#include "io/run_tables.hpp"
#include "io/vtk_writer.hpp"
#include "render/render_error.hpp"
#include "scene/scene_loader.hpp"
#include "sim/advance.hpp"
#include "sim/body_draft.hpp"
#include "sim/scene_limits.hpp"
#include "sim/simulation.hpp"
#include "sph/simd/simd_mode.hpp"
#include "sph/time_step.hpp"

namespace buoy {

std::string default_out_dir(const std::string& scene) {
    return "out/" + std::filesystem::path(scene).stem().string();
}

bool start_recorder_or_report(const RunOptions& options, const WorldDef& def,
                              std::optional<OffscreenRecorder>& recorder) {
    if (!options.render) return true;
    try {
        recorder.emplace(*options.render, def.container.box, def.output.fps);
        return true;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "buoy: --render %s: %s\n", options.render->target.c_str(), e.what());
        return false;
    }
}

void report_rendering(const RunOptions& options, const OffscreenRecorder& recorder, int code) {
    if (options.quiet && code == kExitOk) return;
    std::printf("buoy: rendered %d frames (%dx%d, %s view, %.1f ms each) into %s\n",
                recorder.frames(), options.render->width, options.render->height,
                render_view_name(options.render->view), recorder.mean_ms_per_frame(),
                recorder.target().c_str());
}

void add_run_figures(nlohmann::ordered_json& j, const Simulation& world, size_t frames,
                     double wall_seconds, int threads) {
    const RunStatistics& s = world.stats();
    j["steps"] = s.steps;
    j["frames"] = frames;
    j["simulated_seconds"] = world.time();
    j["wall_seconds"] = wall_seconds;
    j["steps_per_second"] = wall_seconds > 0.0 ? double(s.steps) / wall_seconds : 0.0;
    j["threads"] = threads;
    j["simd"] = world.options().simd.name();
    j["method"] = world.def().solver.method;
}

void add_solver_figures(nlohmann::ordered_json& j, const Simulation& world) {
    const RunStatistics& s = world.stats();
    if (world.def().solver.is_dfsph() && s.steps > 0)
        j["dfsph"] = {
            {"density_iterations_per_step", double(s.density_iterations) / double(s.steps)},
            {"divergence_iterations_per_step", double(s.divergence_iterations) / double(s.steps)},
            {"worst_solve_mean_density_error", s.max_solver_density_error}};
}

void add_step_figures(nlohmann::ordered_json& j, const Simulation& world, long wall_corrections) {
    const RunStatistics& s = world.stats();
    j["time_step"] = {{"min", std::isfinite(s.dt_min) ? s.dt_min : 0.0},
                      {"max", s.dt_max},
                      {"mean", s.steps ? world.time() / double(s.steps) : 0.0}};
    j["wall_corrections"] = wall_corrections;
    j["particle_mass"] = world.params().mass;
    j["speed_of_sound"] = world.params().speed_of_sound;
    j["support_radius"] = world.params().kernel.h;
}

namespace {

void write_summary(const std::string& path, Simulation& world, const std::string& status,
                   const std::string& message, double wall_seconds, size_t frames, int threads,
                   std::optional<double> resumed_at) {
    const RunStatistics& s = world.stats();
    const double evals = std::max<double>(1.0, double(s.density_evaluations));
    nlohmann::ordered_json j;
    j["status"] = status;
    if (!message.empty()) j["message"] = message;
    j["scene"] = world.def().source;
    if (resumed_at) j["resumed_at"] = *resumed_at;  // simulated time the last --resume began at
    j["particles"] = world.fluid().size();
    j["initial_particles"] = world.initial_particles();
    j["emitted_particles"] = world.emitted_particles();
    j["particles_lost"] = s.particles_lost;
    j["boundary_particles"] = world.boundary().size();
    add_run_figures(j, world, frames, wall_seconds, threads);
    add_solver_figures(j, world);
    j["mean_neighbours"] = s.sum_mean_neighbours / evals;
    j["max_density_error"] = s.max_density_error;
    j["mean_density_error"] = s.sum_mean_density_error / evals;
    j["final_max_density_error"] = s.last_density.max_density_error;
    j["final_mean_density_error"] = s.last_density.mean_density_error;
    add_step_figures(j, world, s.wall_corrections);
    const RigidBodies& bodies = world.bodies();
    if (!bodies.empty()) {
        j["coupling"] = bodies.method() == CouplingMethod::Pressure ? "pressure" : "impulse";
        j["body_particles"] = bodies.sampled_particles();
        nlohmann::ordered_json list = nlohmann::json::array();
        for (size_t k = 0; k < bodies.size(); ++k) {
            const BodyState& b = bodies.state(k);
            nlohmann::ordered_json e;
            e["name"] = bodies.def(k).name;
            e["mass"] = bodies.mass(k);
            e["position"] = {b.position.x, b.position.y, b.position.z};
            e["velocity"] = {b.velocity.x, b.velocity.y, b.velocity.z};
            e["speed"] = std::sqrt(glm::dot(b.velocity, b.velocity));
            const glm::dvec3 f = bodies.fluid_force(k);
            e["fluid_force"] = {f.x, f.y, f.z};
            // Draft, beside what Archimedes predicts for a floating body.
            const BodyDef& def = bodies.def(k);
            e["draft"] = body_draft(world, k);
            if (def.density >= world.params().rest_density)
                e["expected_draft"] = "sinks";
            else if (const auto d = floating_draft(def, world.params().rest_density))
                e["expected_draft"] = *d;
            list.push_back(e);
        }
        j["bodies"] = list;
    }
    write_file_atomically(path, j.dump(2) + "\n");
}

// The checkpoint of --resume, restored into `world`, or nullopt after printing why it cannot
// be (exit 2): none there, not a checkpoint, written for another scene, or already at the end.
std::optional<Checkpoint> read_checkpoint_or_report(const std::string& path,
                                                    const std::string& scene, uint64_t fingerprint,
                                                    const WorldDef& def, Simulation& world) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        std::fprintf(stderr,
                     "buoy: --resume: %s: no checkpoint there (it is written with each frame "
                     "of a run unless the scene's output.checkpoint is false; --out names the "
                     "run's folder)\n",
                     path.c_str());
        return std::nullopt;
    }
    try {
        Checkpoint c = read_whole_checkpoint_file(path);
        if (c.scene_fingerprint != fingerprint) {
            std::fprintf(stderr,
                         "buoy: --resume: %s was written for another version of %s: a run "
                         "continues only with the scene it began with (--duration sets how "
                         "long it runs)\n",
                         path.c_str(), scene.c_str());
            return std::nullopt;
        }
        world.restore_state(c.world);
        if (world.time() >= def.duration - 1e-9) {
            std::fprintf(stderr,
                         "buoy: --resume: %s is at t = %g s, and the run ends at %g s: give a "
                         "longer --duration\n",
                         path.c_str(), world.time(), def.duration);
            return std::nullopt;
        }
        return c;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "buoy: --resume: %s: cannot continue from it: %s\n", path.c_str(),
                     e.what());
        return std::nullopt;
    }
}

// The frames still to write at the scene's frame rate, each with the fluid at the most
// particles its blocks and nozzles allow, against the disk's free bytes: a warning, not a
// refusal (the disk may be freed as it runs).
void warn_if_the_disk_is_short(const std::string& out, const WorldDef& def, const Simulation& world,
                               double fluid_frame_bytes, double body_frame_bytes) {
    const double particles = std::max<double>(1.0, double(world.fluid().size()));
    const double most = std::max(particles, fluid_particle_bound(def).total());
    const double per_frame = fluid_frame_bytes / particles * most + body_frame_bytes;
    const double frames = std::ceil((def.duration - world.time()) * def.output.fps);
    const std::string warning =
        disk_space_warning(out, frames, per_frame, def.output.fps, free_disk_bytes(out));
    if (!warning.empty()) std::fprintf(stderr, "buoy: warning: --out %s\n", warning.c_str());
}

}  // namespace

std::optional<WorldDef> load_scene_or_report(const std::string& path, std::string* text) {
    try {
        if (!text) return load_scene(path);
        *text = read_scene_file(path);
        return parse_scene(*text, path);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "buoy: %s\n", e.what());
        return std::nullopt;
    }
}

ExecutionOptions command_execution_options(int threads, const SimdChoice& simd) {
    ExecutionOptions options;
    options.threads = threads;
    options.simd = simd;
    options.memory_budget_bytes = 0.9 * available_memory_bytes();
    return options;
}

int run_command(const RunOptions& options) {
    std::string scene_text;
    std::optional<WorldDef> loaded = load_scene_or_report(options.scene, &scene_text);
    if (!loaded) return kExitBadInput;
    WorldDef& def = *loaded;
    if (options.duration) def.duration = *options.duration;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

    std::optional<Simulation> world;
    try {
        world.emplace(def, command_execution_options(threads, options.simd));
    } catch (const SceneError& e) {
        std::fprintf(stderr, "buoy: %s\n", e.what());
        return kExitBadInput;
    }

    const uint64_t fingerprint = scene_fingerprint(scene_text);
    const std::string slow = tiny_time_step_warning(def.solver, world->params());
    if (!slow.empty())
        std::fprintf(stderr, "buoy: warning: %s: %s\n", options.scene.c_str(), slow.c_str());

    const std::string out =
        options.out_dir.empty() ? default_out_dir(options.scene) : options.out_dir;
    std::error_code ec;
    // --resume into a folder that is not there: say so (read_checkpoint_or_report) rather
    // than leave an empty folder behind.
    if (!options.resume) std::filesystem::create_directories(out, ec);
    if (options.resume && !std::filesystem::is_directory(out, ec)) {
        std::fprintf(stderr,
                     "buoy: --resume: %s: no such folder (--out names the folder of the run to "
                     "continue)\n",
                     out.c_str());
        return kExitBadInput;
    }
    if (ec || !std::filesystem::is_directory(out)) {
        std::fprintf(stderr, "buoy: --out %s: cannot create the output folder: %s\n", out.c_str(),
                     ec.message().c_str());
        return kExitBadInput;
    }
    // --resume: the run's state and files at its last frame.
    std::optional<Checkpoint> resumed;
    const std::string checkpoint_path = out + "/checkpoint.bin";
    if (options.resume) {
        resumed =
            read_checkpoint_or_report(checkpoint_path, options.scene, fingerprint, def, *world);
        if (!resumed) return kExitBadInput;
    }
    // Frames of an earlier run in the same folder would mix with ours in ParaView; a resumed
    // run keeps those up to its checkpoint.
    const size_t kept = resumed ? resumed->frame_times.size() : 0;
    remove_frame_files(out, "particles_", ".vtu", kept);
    remove_frame_files(out, "bodies_", ".vtu", kept);
    if (!resumed) std::filesystem::remove(checkpoint_path, ec);

    std::optional<OffscreenRecorder> recorder;
    if (!start_recorder_or_report(options, def, recorder)) return kExitFailure;

    const long steps_before = world->stats().steps;
    install_interrupt_handler();
    const auto wall_start = std::chrono::steady_clock::now();
    auto wall = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    };

    std::string status = "completed", message;
    int code = kExitOk;
    size_t frames = 0;
    try {
        // The tank and its obstacles, for ParaView beside the particles (static: the tank's
        // frame).
        write_file_atomically(out + "/container.vtu",
                              mesh_to_vtu(container_surface(def.container, def.obstacles), "part"));
        PvdSeries series(out, "particles");
        std::optional<CsvWriter> probes;
        if (resumed)
            probes.emplace(out + "/probes.csv", resumed->probes_bytes);
        else
            probes.emplace(out + "/probes.csv", probe_columns(def));
        const RigidBodies& bodies = world->bodies();
        std::optional<CsvWriter> body_rows;
        std::optional<PvdSeries> body_series;
        if (!bodies.empty()) {
            if (resumed)
                body_rows.emplace(out + "/bodies.csv", resumed->bodies_bytes);
            else
                body_rows.emplace(out + "/bodies.csv", body_columns());
            body_series.emplace(out, "bodies");
        }
        // The fluid's mean force on the container over each frame (docs/scene-format.md,
        // output.loads), from the impulse the world sums; the first row ends the first frame.
        std::optional<CsvWriter> loads;
        if (def.output.loads) {
            if (resumed)
                loads.emplace(out + "/loads.csv", resumed->loads_bytes);
            else
                loads.emplace(out + "/loads.csv",
                              std::vector<std::string>{"time", "fx", "fy", "fz"});
        }
        LoadRows load_rows(world->time(), world->stats().container_impulse);
        std::vector<double> frame_times;
        if (resumed) {
            frame_times = resumed->frame_times;
            if (def.output.particles) series.continue_after(frame_times);
            if (body_series) body_series->continue_after(frame_times);
        }
        const double wall_before = resumed ? resumed->wall_seconds : 0.0;
        Progress progress(Progress::detect(options.quiet), def.duration);

        // output.probe_fps: rows of means over the values taken at every step's start,
        // instead of a row with each frame.
        std::optional<ProbeMeans> probe_means;
        if (def.output.probe_fps > 0.0) {
            probe_means.emplace(def.output.probe_fps, probe_columns(def).size() - 1);
            if (resumed) probe_means->restore(resumed->probe_means);
            world->set_step_start_observer(
                [&] { probe_means->add(world->time(), probe_row(*world), *probes); });
        }
        bool disk_checked = false;
        auto write_frame = [&] {
            if (probe_means)
                world->refresh();  // the frame's density
            else
                probes->row(world->time(), probe_row(*world));  // refreshes density
            double fluid_bytes = 0.0, body_bytes = 0.0;
            if (def.output.particles) {
                std::string vtu = fluid_to_vtu(world->fluid());
                fluid_bytes = double(vtu.size());
                series.add_frame(world->time(), vtu);
            }
            if (!bodies.empty()) {
                add_body_rows(*body_rows, world->time(), bodies);
                std::string vtu = mesh_to_vtu(body_surfaces(bodies));
                body_bytes = double(vtu.size());
                body_series->add_frame(world->time(), vtu);
            }
            if (!disk_checked) {
                disk_checked = true;
                warn_if_the_disk_is_short(out, def, *world, fluid_bytes, body_bytes);
            }
            if (loads) load_rows.add(*loads, world->time(), world->stats().container_impulse);
            if (recorder) recorder->record(*world);
            ++frames;
            // After the frame's files: the checkpoint never runs ahead of them.
            frame_times.push_back(world->time());
            if (!def.output.checkpoint) return;
            Checkpoint c = frame_checkpoint(fingerprint, frame_times, *probes,
                                            body_rows ? &*body_rows : nullptr,
                                            loads ? &*loads : nullptr, wall_before + wall());
            if (probe_means) c.probe_means = probe_means->save();
            c.world = world->save_state();
            write_file_atomically(checkpoint_path, encode_checkpoint(c));
        };

        if (resumed)
            frames = resumed->frame_times.size();
        else
            write_frame();
        const double frame_dt = 1.0 / def.output.fps;
        try {
            while (world->time() < def.duration - kTimeEpsilon) {
                const double frame_end = std::min(def.duration, double(frames) * frame_dt);
                advance_to(*world, frame_end, [&] {
                    progress.update(world->time(), world->stats().steps, world->fluid().size());
                    return interrupts() < 2;  // a second Ctrl-C: stop now
                });
                // The frame's end, or, stopped within it, the time it stopped: the files then
                // end where the run did (the summary's state is the last frame's).
                write_frame();
                if (interrupts() >= 1) break;  // a first Ctrl-C: this frame was the last
            }
        } catch (const SimulationError& e) {
            status = "blew_up";
            message = e.what();
            code = kExitBlewUp;
        }
        // The last interval's row, at the time the run ended (not after a blow-up: its state
        // is not finite).
        if (probe_means && code == kExitOk)
            probe_means->finish(world->time(), probe_row(*world), *probes);
        world->set_step_start_observer(nullptr);
        progress.finish(world->time(), world->stats().steps, world->fluid().size());
        if (recorder) recorder->finish();
        if (code == kExitOk && interrupts() > 0) {
            status = "interrupted";
            message = "stopped by a signal at t = " + std::to_string(world->time()) + " s";
            code = kExitInterrupted;
        }
        write_summary(out + "/summary.json", *world, status, message, wall_before + wall(), frames,
                      threads,
                      resumed ? std::optional<double>(resumed->frame_times.back()) : std::nullopt);
    } catch (const std::runtime_error& e) {
        world->set_step_start_observer(nullptr);  // it refers to what the try block held
        // A write that failed (a full disk): the frames before it and their checkpoint are
        // whole, and the run can go on from them.
        std::fprintf(stderr, "buoy: %s\n", e.what());
        if (frames > 0 && std::filesystem::is_regular_file(checkpoint_path, ec))
            std::fprintf(stderr,
                         "buoy: the %zu frames written are kept; once there is room, "
                         "--resume --out %s continues from the last of them\n",
                         frames, out.c_str());
        return kExitFailure;
    }

    const RunStatistics& s = world->stats();
    if (code == kExitBlewUp) std::fprintf(stderr, "buoy: error: %s\n", message.c_str());
    if (code == kExitInterrupted) std::fprintf(stderr, "buoy: interrupted: %s\n", message.c_str());
    if (!options.quiet || code != kExitOk)
        std::printf(
            "buoy: %s: %zu particles, %ld steps, %.3f s simulated in %.1f s (%.0f steps/s, %d "
            "threads); "
            "%zu frames in %s\n",
            status.c_str(), world->fluid().size(), s.steps, world->time(), wall(),
            wall() > 0 ? double(s.steps - steps_before) / wall() : 0.0, threads, frames,
            out.c_str());
    // Spray thrown above an open top's headroom leaves the grid and is removed: say so, not
    // only in summary.json.
    if (s.particles_lost > 0 && (!options.quiet || code != kExitOk))
        std::printf(
            "buoy: %ld particles left the domain above the open top and were removed "
            "(particles_lost in summary.json)\n",
            s.particles_lost);
    if (recorder) report_rendering(options, *recorder, code);
    return code;
}

}  // namespace buoy
