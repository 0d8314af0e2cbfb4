// The `buoy` command: `buoy run SCENE` (headless simulation with output files, optionally
// rendered offscreen), `buoy view [SCENE]` (the real-time viewer) and `buoy bench` (steps per
// second of a built-in or given scene, and the renderer's ms per frame).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <omp.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include "app/commands/bench_command.hpp"
#include "app/commands/distributed_bench.hpp"
#include "app/commands/distributed_run.hpp"
#include "app/commands/mpi_launch.hpp"
#include "app/commands/run_command.hpp"
#include "render/image_size.hpp"
#include "scene/builtin_scenes.hpp"
#include "sph/simd/simd_mode.hpp"
#include "viewer/viewer_app.hpp"

namespace {

// Seconds: a finite number, above zero or at least zero. (CLI11's PositiveNumber lets "nan"
// through, and names the end of its range in 309 digits.)
CLI::Validator seconds(bool zero_allowed) {
    return CLI::Validator(
        [zero_allowed](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            const bool number = end != text.c_str() && *end == '\0' && std::isfinite(v);
            if (number && (zero_allowed ? v >= 0.0 : v > 0.0)) return {};
            return std::string("must be a finite number of seconds ") +
                   (zero_allowed ? ">= 0" : "> 0") + " (got '" + text + "')";
        },
        zero_allowed ? "SECONDS >= 0" : "SECONDS > 0");
}

}  // namespace

int main(int argc, char** argv) {
    // Under mpirun, every process reads the same command line: rank 0 alone says what is wrong
    // with it (the others' stderr is closed until a run starts).
    const buoy::MpiLaunch launch = buoy::mpi_launch_from_environment();
    const int saved_stderr = launch.rank > 0 ? dup(STDERR_FILENO) : -1;
    if (saved_stderr >= 0 && !std::freopen("/dev/null", "w", stderr)) return buoy::kExitFailure;
    auto restore_stderr = [&] {
        if (saved_stderr < 0) return;
        std::fflush(stderr);
        dup2(saved_stderr, STDERR_FILENO);
    };
    CLI::App app{"Buoy: SPH fluid simulation with rigid-body coupling"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("buoy ") + BUOY_VERSION);

    buoy::RunOptions run;
    double duration = -1.0;
    CLI::App* run_cmd =
        app.add_subcommand("run", "Run a scene headless and write its output files");
    run_cmd->add_option("scene", run.scene, "Scene file (JSON, see docs/scene-format.md)")
        ->required();
    run_cmd->add_option("--duration", duration, "Simulated seconds (default: the scene's duration)")
        ->check(seconds(false));
    run_cmd->add_option("--out", run.out_dir, "Output folder (default: out/<scene name>)");
    run_cmd->add_option("--threads", run.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    run_cmd->add_flag("--quiet", run.quiet, "No progress output");
    run_cmd->add_flag("--resume", run.resume,
                      "Continue the run in the output folder from its last frame (its "
                      "checkpoint.bin), up to --duration");
    std::string render_target, render_size = "1280x720", render_view = "full", camera;
    run_cmd->add_option("--render", render_target,
                        "Render every output frame offscreen: PNG frames into a folder, or a "
                        "video when the name ends in .mp4 (needs ffmpeg)");
    run_cmd->add_option("--render-size", render_size, "Rendered frame size WxH (default 1280x720)");
    run_cmd->add_option("--render-view", render_view,
                        "full, normals, depth, or particles coloured by speed, density, pressure");
    run_cmd->add_option("--camera", camera,
                        "YAW,PITCH[,DISTANCE]: degrees about the container's centre, metres "
                        "(default: framing the container)");
    // The neighbour sums' implementation: the scalar reference, the best SIMD target of this
    // CPU (auto), or one named target. The environment variable BUOY_SIMD sets the default.
    const char* simd_env = std::getenv("BUOY_SIMD");
    std::string simd = simd_env ? simd_env : "auto";
    const std::string simd_help = "Neighbour sums: " + buoy::simd_choices() + " (default auto)";
    run_cmd->add_option("--simd", simd, simd_help);

    buoy::BenchOptions bench;
    CLI::App* bench_cmd =
        app.add_subcommand("bench", "Measure steps per second and the cost of each stage");
    bench_cmd->add_option("--scene", bench.scene,
                          "Built-in scene (" + buoy::builtin_scene_names() + ") or a scene file");
    bench_cmd
        ->add_option("--particles", bench.particles, "Rescale the scene to about N fluid particles")
        ->check(CLI::Range(100L, 100000000L));
    bench_cmd->add_option("--steps", bench.steps, "Timed steps per repeat")
        ->check(CLI::Range(1, 1000000));
    bench_cmd->add_option("--warmup", bench.warmup, "Untimed steps first")
        ->check(CLI::Range(0, 1000000));
    bench_cmd->add_option("--repeats", bench.repeats, "Timed repeats (the median is reported)")
        ->check(CLI::Range(1, 1000));
    bench_cmd->add_option("--threads", bench.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    bench_cmd->add_flag("--json", bench.json, "Print one JSON object");
    bench_cmd->add_flag("--quiet", bench.quiet, "No progress output");
    bench_cmd->add_flag("--baseline", bench.baseline,
                        "Also time the scalar loops on 1 thread, repeats taking turns with these, "
                        "and report the speed-up");
    bench_cmd->add_flag("--scaling", bench.scaling,
                        "Also time the same SIMD path on 1 thread, repeats taking turns with "
                        "these, and report the speed-up");
    bench_cmd->add_option("--simd", simd, simd_help);
    std::string bench_render;
    bench_cmd->add_option("--render", bench_render,
                          "Also time the renderer offscreen at this size WxH (e.g. 1280x720)");
    bench_cmd
        ->add_option(
            "--method", bench.method,
            "Solver: wcsph or dfsph (default: the scene's; dfsph takes CFL steps up to 5 ms)")
        ->check(CLI::IsMember({"wcsph", "dfsph"}));

    buoy::ViewerOptions view;
    view.scene = "scenes/ball_drop.json";
    std::string view_size = "1280x720", view_mode = "full";
    int view_threads = 0;
    double screenshot_after = -1.0;
    CLI::App* view_cmd =
        app.add_subcommand("view", "Open the real-time viewer (H in the window lists the keys)");
    view_cmd->add_option("scene", view.scene, "Scene file (default scenes/ball_drop.json)");
    view_cmd->add_option("--size", view_size, "Window size WxH (default 1280x720)");
    view_cmd->add_option("--view", view_mode,
                         "Start view: full, normals, depth, speed, density, pressure");
    view_cmd->add_option("--threads", view_threads, "Solver threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    view_cmd->add_option("--capture-dir", view.capture_dir,
                         "Where S (screenshots) and V (recordings) write (default out/view)");
    view_cmd->add_option("--status-file", view.status_file,
                         "Rewrite this JSON file with the viewer's state four times a second");
    view_cmd
        ->add_option("--screenshot-after", screenshot_after,
                     "Take a screenshot once this many seconds are simulated, then quit")
        ->check(seconds(true));
    view_cmd->add_flag("--paused", view.paused, "Start paused (Space resumes)");
    view_cmd->add_option("--simd", simd, simd_help);

    // CLI11 would say "A subcommand is required" for a misspelt one.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
            known = known || sub->get_name() == argv[1];
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!known) {
            std::fprintf(stderr, "buoy: '%s' is not a command: %s (see buoy --help)\n", argv[1],
                         names.c_str());
            return buoy::kExitBadInput;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other input error.
        std::fprintf(stderr, "buoy: %s (see buoy --help)\n", e.what());
        return buoy::kExitBadInput;
    }
    if (duration > 0.0) run.duration = duration;
    if (!render_target.empty()) {
        if (const auto error = buoy::parse_recording_options(render_target, render_size,
                                                             render_view, camera, run.render)) {
            std::fprintf(stderr, "buoy: %s\n", error->c_str());
            return buoy::kExitBadInput;
        }
    }
    const std::optional<buoy::SimdChoice> simd_choice = buoy::parse_simd_choice(simd);
    if (!simd_choice) {
        const bool from_env = simd_env && simd == simd_env;
        std::fprintf(stderr, "buoy: %s: '%s' is not one of: %s\n",
                     from_env ? "BUOY_SIMD" : "--simd", simd.c_str(), buoy::simd_choices().c_str());
        return buoy::kExitBadInput;
    }
    run.simd = bench.simd = *simd_choice;
    restore_stderr();
    if (*run_cmd && launch.split()) return buoy::distributed_run_command(run, launch, &argc, &argv);
    if (*run_cmd) return buoy::run_command(run);
    if (*bench_cmd) {
        if (!bench_render.empty()) {
            if (const auto error = buoy::parse_image_size(
                    "--render", bench_render, 16, 8192, bench.render_width, bench.render_height)) {
                std::fprintf(stderr, "buoy: %s\n", error->c_str());
                return buoy::kExitBadInput;
            }
        }
        if (launch.split()) return buoy::distributed_bench_command(bench, launch, &argc, &argv);
        return buoy::bench_command(bench);
    }
    if (*view_cmd) {
        if (const auto error =
                buoy::parse_image_size("--size", view_size, 64, 8192, view.width, view.height)) {
            std::fprintf(stderr, "buoy: %s\n", error->c_str());
            return buoy::kExitBadInput;
        }
        const auto mode = buoy::parse_render_view(view_mode);
        if (!mode) {
            std::fprintf(stderr, "buoy: --view: '%s' is not one of: %s\n", view_mode.c_str(),
                         buoy::render_view_choices().c_str());
            return buoy::kExitBadInput;
        }
        view.view = *mode;
        if (screenshot_after >= 0.0) view.screenshot_after = screenshot_after;
        view.execution = buoy::command_execution_options(
            view_threads > 0 ? view_threads : omp_get_max_threads(), *simd_choice);
        const std::optional<buoy::WorldDef> def = buoy::load_scene_or_report(view.scene);
        if (!def) return buoy::kExitBadInput;
        switch (buoy::run_viewer(*def, view)) {
            case buoy::ViewerExit::Closed:
                return buoy::kExitOk;
            case buoy::ViewerExit::BadScene:
                return buoy::kExitBadInput;
            case buoy::ViewerExit::Failed:
                break;
        }
        return buoy::kExitFailure;
    }
    return buoy::kExitBadInput;
}
