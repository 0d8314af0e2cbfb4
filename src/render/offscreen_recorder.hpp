#pragma once
// Renders a world's output frames offscreen (EGL, no display) into numbered PNGs in a folder
// or into one MP4 video.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/fluid_renderer.hpp"
#include "render/frame_snapshot.hpp"
#include "render/headless_context.hpp"
#include "render/orbit_camera.hpp"
#include "render/render_targets.hpp"
#include "render/video_writer.hpp"

namespace buoy {

class Simulation;

struct RecordingOptions {
    std::string target;  // a folder for PNG frames, or a file ending in .mp4
    int width = 1280, height = 720;
    RenderView view = RenderView::Full;
    // Camera about the container's framing: yaw and pitch in degrees, distance in metres.
    std::optional<float> yaw, pitch, distance;
};

bool is_video_target(const std::string& target);

class OffscreenRecorder {
  public:
    // Creates the context, the renderer and the output; throws RenderError or
    // std::runtime_error (no ffmpeg, a folder that cannot be made).
    OffscreenRecorder(const RecordingOptions& options, const Aabb& container, double fps);
    // Renders the world's current state as the next frame.
    void record(const Simulation& world);
    // The same with the particles of `fluid` (capture_snapshot's second form).
    void record(const Simulation& world, const FluidState& fluid);
    // Finishes the video (PNG frames are complete as they are written).
    void finish();
    int frames() const { return frames_; }
    double mean_ms_per_frame() const { return frames_ ? render_seconds_ * 1000.0 / frames_ : 0.0; }
    const std::string& target() const { return options_.target; }
    const OrbitCamera& camera() const { return camera_; }

  private:
    RecordingOptions options_;
    HeadlessContext context_;
    FluidRenderer renderer_;
    OffscreenTarget output_;
    OrbitCamera camera_;
    FrameSnapshot snapshot_;
    std::vector<unsigned char> pixels_;
    std::unique_ptr<VideoWriter> video_;
    int frames_ = 0;
    double render_seconds_ = 0.0;
};

}  // namespace buoy

namespace buoy {

// Fills `out` from the command line's --render, --render-size (WxH), --render-view and
// --camera (YAW,PITCH[,DISTANCE]); returns a one-line error naming the option and value.
std::optional<std::string> parse_recording_options(const std::string& target,
                                                   const std::string& size, const std::string& view,
                                                   const std::string& camera,
                                                   std::optional<RecordingOptions>& out);

}  // namespace buoy
