#pragma once
// `buoy view`: a GLFW window with the renderer, the design's keys, mouse camera control, a
// grab tool and a Dear ImGui panel; the solver runs on its own thread (simulation_runner).
#include <optional>
#include <string>

#include "render/fluid_renderer.hpp"

namespace buoy {

struct ViewerOptions {
    std::string scene;
    int width = 1280, height = 720;
    RenderView view = RenderView::Full;
    std::string capture_dir = "out/view";    // screenshots (S) and recordings (V)
    std::string status_file;                 // JSON status, rewritten four times a second
    std::optional<double> screenshot_after;  // simulated seconds: screenshot, then quit
    bool paused = false;
};

// Returns the process exit status; says in one line when there is no display.
int run_viewer(const ViewerOptions& options);

}  // namespace buoy
