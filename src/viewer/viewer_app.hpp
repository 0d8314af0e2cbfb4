#pragma once
// `buoy view`: a GLFW window with the renderer, the design's keys, mouse camera control, a
// grab tool and a Dear ImGui panel; the solver runs on its own thread (simulation_runner).
#include <optional>
#include <string>

#include "buoy/scene.hpp"
#include "render/fluid_renderer.hpp"
#include "sim/simulation.hpp"

namespace buoy {

struct ViewerOptions {
    std::string scene;  // the scene's file, for messages
    int width = 1280, height = 720;
    RenderView view = RenderView::Full;
    std::string capture_dir = "out/view";    // screenshots (S) and recordings (V)
    std::string status_file;                 // JSON status, rewritten four times a second
    std::optional<double> screenshot_after;  // simulated seconds: screenshot, then quit
    bool paused = false;
    ExecutionOptions execution;  // the solver's threads, SIMD path and memory budget
};

// How the viewer ended.
enum class ViewerExit {
    Closed,    // the window was closed (or the screenshot taken)
    BadScene,  // the scene could not be built (the message is printed)
    Failed     // no display, no OpenGL 3.3 window, a rendering error (the message is printed)
};

// Opens the window on the scene `def` and runs it until closed; says in one line what failed.
ViewerExit run_viewer(const WorldDef& def, const ViewerOptions& options);

}  // namespace buoy
