#pragma once
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "buoy/scene.hpp"
#include "render/offscreen_recorder.hpp"
#include "sim/simulation.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

// Exit statuses of the `buoy` command.
enum ExitCode : int {
    kExitOk = 0,
    kExitFailure = 1,       // I/O or an internal error
    kExitBadInput = 2,      // bad scene or command line
    kExitBlewUp = 3,        // the simulation diverged; frames so far are kept
    kExitInterrupted = 130  // Ctrl-C (SIGINT) or SIGTERM; files closed validly
};

struct RunOptions {
    std::string scene;
    std::optional<double> duration;
    std::string out_dir;  // empty: out/<scene name>
    int threads = 0;      // 0: OpenMP's default
    SimdChoice simd = SimdChoice::best();
    bool quiet = false;
    // --resume: continue the run whose checkpoint.bin is in the output folder.
    bool resume = false;
    // --render: PNG frames into a folder or an MP4, drawn offscreen at each output frame.
    std::optional<RecordingOptions> render;
};

int run_command(const RunOptions& options);

// The output folder of a run without --out: out/<the scene file's stem>.
std::string default_out_dir(const std::string& scene);
// summary.json's figures alike for one process and several: steps, frames, simulated and
// wall seconds, steps per second, threads, SIMD path and method;
void add_run_figures(nlohmann::ordered_json& summary, const Simulation& world, size_t frames,
                     double wall_seconds, int threads);
// and the time steps, the safety net's corrections (summed over the processes of a split run),
// particle mass, speed of sound and support radius.
void add_step_figures(nlohmann::ordered_json& summary, const Simulation& world,
                      long wall_corrections);
// DFSPH's iterations per step and its worst solve (the same on every process of a split run).
void add_solver_figures(nlohmann::ordered_json& summary, const Simulation& world);

// --render's recorder, made before any simulation time (a missing ffmpeg or OpenGL fails
// first); false after printing why it cannot be made. Nothing is made without --render.
bool start_recorder_or_report(const RunOptions& options, const WorldDef& def,
                              std::optional<OffscreenRecorder>& recorder);
// The line saying what --render drew (unless quiet and the run ended well).
void report_rendering(const RunOptions& options, const OffscreenRecorder& recorder, int code);

// The command's worlds: `threads` threads, the SIMD path `simd`, and nine tenths of the memory
// available as they start (the rest for the process's other needs and the system).
ExecutionOptions command_execution_options(int threads, const SimdChoice& simd);

// The scene file, or nullopt after printing its one-line error ("buoy: FILE: KEY: ...").
// With `text`, also the file's text, read once with the scene.
std::optional<WorldDef> load_scene_or_report(const std::string& path, std::string* text = nullptr);

}  // namespace buoy
