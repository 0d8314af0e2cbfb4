#pragma once
// Times the renderer offscreen on a world's current state: the median wall time of a frame
// (every pass, finished with glFinish, no read-back) for the full view (with the surface's
// passes at full and at half resolution) and the speed view.
#include <map>
#include <string>

namespace buoy {

class Simulation;

struct RenderTiming {
    std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::map<std::string, double> median_ms;  // "full", "full_half_res_surface", "speed"
};

// Throws RenderError when no offscreen context can be made.
RenderTiming time_rendering(const Simulation& world, int width, int height, int frames);

}  // namespace buoy
