#include "render/render_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "render/fluid_renderer.hpp"
#include "render/frame_snapshot.hpp"
#include "render/headless_context.hpp"
#include "render/render_targets.hpp"

namespace buoy {

RenderTiming time_rendering(const Simulation& world, int width, int height, int frames) {
    HeadlessContext context;
    FluidRenderer renderer;
    OffscreenTarget target(width, height);
    FrameSnapshot snapshot;
    capture_snapshot(world, snapshot);
    const OrbitCamera camera = OrbitCamera::framing(snapshot.container);
    RenderTiming timing;
    timing.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    struct Case {
        const char* name;
        RenderView view;
        float surface_scale;
    };
    for (const Case& c : {Case{"full", RenderView::Full, 1.0f},
                          Case{"full_half_res_surface", RenderView::Full, 0.5f},
                          Case{"speed", RenderView::Speed, 1.0f}}) {
        const RenderView view = c.view;
        renderer.set_surface_scale(c.surface_scale);
        std::vector<double> ms;
        for (int k = 0; k < frames + 1; ++k) {
            const auto start = std::chrono::steady_clock::now();
            renderer.upload(snapshot);
            renderer.render(camera, view, width, height, target.framebuffer());
            glFinish();
            const double t =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
            if (k > 0) ms.push_back(t);  // the first frame creates the targets
        }
        std::sort(ms.begin(), ms.end());
        timing.median_ms[c.name] = ms[ms.size() / 2];
    }
    return timing;
}

}  // namespace buoy
