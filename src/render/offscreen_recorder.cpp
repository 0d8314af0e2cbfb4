#include "render/offscreen_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/frame_files.hpp"
#include "render/image_size.hpp"
#include "render/png_image.hpp"
#include "sim/simulation.hpp"

namespace buoy {

bool is_video_target(const std::string& target) {
    return std::filesystem::path(target).extension() == ".mp4";
}

OffscreenRecorder::OffscreenRecorder(const RecordingOptions& options, const Aabb& container,
                                     double fps)
    : options_(options),
      output_(options.width, options.height),
      camera_(OrbitCamera::framing(container)) {
    if (options.yaw) camera_.yaw_degrees = *options.yaw;
    if (options.pitch) camera_.pitch_degrees = *options.pitch;
    if (options.distance) camera_.distance = *options.distance;
    if (is_video_target(options.target)) {
        video_ = std::make_unique<VideoWriter>(options.target, options.width, options.height, fps);
        return;
    }
    std::error_code ec;
    std::filesystem::create_directories(options.target, ec);
    if (ec || !std::filesystem::is_directory(options.target))
        throw std::runtime_error("cannot create the folder: " + ec.message());
    // Frames of an earlier, longer run would look like part of this one.
    remove_frame_files(options.target, "frame_", ".png");
}

void OffscreenRecorder::record(const Simulation& world) {
    record(world, world.fluid());
}

void OffscreenRecorder::record(const Simulation& world, const FluidState& fluid) {
    const auto start = std::chrono::steady_clock::now();
    capture_snapshot(world, fluid, snapshot_);
    renderer_.upload(snapshot_);
    renderer_.render(camera_, options_.view, options_.width, options_.height,
                     output_.framebuffer());
    output_.read_pixels(pixels_);
    render_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (video_) {
        video_->add_frame(pixels_.data());
    } else {
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%05d.png", frames_);
        write_png(options_.target + name, pixels_.data(), options_.width, options_.height);
    }
    ++frames_;
}

void OffscreenRecorder::finish() {
    if (video_) video_->close();
}

}  // namespace buoy

namespace buoy {

std::optional<std::string> parse_recording_options(const std::string& target,
                                                   const std::string& size, const std::string& view,
                                                   const std::string& camera,
                                                   std::optional<RecordingOptions>& out) {
    RecordingOptions o;
    o.target = target;
    int w = 0, h = 0;
    if (auto error = parse_image_size("--render-size", size, 16, 8192, w, h)) return error;
    if (is_video_target(target) && (w % 2 || h % 2))
        return "--render-size: '" + size + "' must be even in both directions for an MP4";
    o.width = w;
    o.height = h;
    const auto v = parse_render_view(view);
    if (!v) return "--render-view: '" + view + "' is not one of: " + render_view_choices();
    o.view = *v;
    if (!camera.empty()) {
        float yaw = 0, pitch = 0, distance = 0;
        char tail = 0;
        const int n = std::sscanf(camera.c_str(), "%f,%f,%f%c", &yaw, &pitch, &distance, &tail);
        // Written so that NaN fails each test.
        const bool pitch_ok = pitch >= -89.0f && pitch <= 89.0f;
        const bool distance_ok = n == 2 || (distance > 0.0f && std::isfinite(distance));
        if (n < 2 || n > 3 || !std::isfinite(yaw) || !pitch_ok || !distance_ok)
            return "--camera: '" + camera +
                   "' is not YAW,PITCH[,DISTANCE] (degrees, pitch within +-89, metres > 0)";
        o.yaw = yaw;
        o.pitch = pitch;
        if (n == 3) o.distance = distance;
    }
    out = o;
    return std::nullopt;
}

}  // namespace buoy
