#include "viewer/viewer_app.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "buoy/scene.hpp"
#include "io/atomic_file.hpp"
#include "render/png_image.hpp"
#include "render/read_pixels.hpp"
#include "render/render_error.hpp"
#include "render/video_writer.hpp"
#include "viewer/simulation_runner.hpp"

namespace buoy {
namespace {

using Clock = std::chrono::steady_clock;

std::string g_glfw_error;

void on_glfw_error(int code, const char* description) {
    g_glfw_error = std::string(description) + " (GLFW error " + std::to_string(code) + ")";
}

const char* const kHelp[][2] = {
    {"F", "full view: the fluid surface"},
    {"N", "normals view"},
    {"D", "depth view"},
    {"P", "particles coloured by speed, density, pressure (press again for the next)"},
    {"Space", "pause / resume"},
    {"Up", "pour more water"},
    {"Down", "drop the ball from above the water"},
    {"Left, Right", "shake the tank left or right (one sloshing period)"},
    {"R", "reset the scene"},
    {"S", "screenshot (PNG)"},
    {"V", "start / stop recording an MP4"},
    {"H", "this help"},
    {"Tab", "show / hide the panel"},
    {"Esc", "quit"},
    {"left drag", "orbit (change the view direction)"},
    {"right drag", "pan"},
    {"scroll", "zoom"},
    {"Ctrl + left drag", "push the water"},
};

class Viewer {
  public:
    Viewer(const ViewerOptions& options, GLFWwindow* window, SimulationRunner& runner)
        : options_(options),
          window_(window),
          runner_(runner),
          camera_(OrbitCamera::framing(runner.def().container.box)),
          home_camera_(camera_),
          view_(options.view),
          front_(std::make_unique<FrameSnapshot>()) {
        const glm::vec3 e = runner.def().container.box.extent();
        grab_radius_ = 0.15f * std::max({e.x, e.y, e.z});
        // On a software renderer the surface's per-pixel passes cost most of a frame: run
        // them at half resolution (the composite stays at full).
        const std::string gl = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const bool software_gl =
            gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
        renderer_.set_surface_scale(software_gl ? 0.5f : 1.0f);
    }

    ViewerExit loop();

    void on_key(int key, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double dy);

  private:
    void draw_panel(const RunnerStatus& status);
    void draw_help();
    void take_screenshot(int width, int height);
    void toggle_recording();  // at the window's framebuffer size
    void write_status(const RunnerStatus& status);
    glm::vec3 point_under_cursor(double x, double y) const;
    glm::vec3 screen_axis(float sign) const;
    std::string capture_path(const char* stem, const char* extension);

    ViewerOptions options_;
    GLFWwindow* window_;
    SimulationRunner& runner_;
    FluidRenderer renderer_;
    OrbitCamera camera_, home_camera_;
    RenderView view_;
    std::unique_ptr<FrameSnapshot> front_;
    bool have_frame_ = false;
    bool show_panel_ = true, show_help_ = false;
    bool screenshot_requested_ = false, quit_after_screenshot_ = false;
    std::unique_ptr<VideoWriter> video_;
    std::string video_path_;
    Clock::time_point last_video_frame_;
    std::vector<unsigned char> pixels_;
    double last_x_ = 0, last_y_ = 0;
    bool grabbing_ = false;
    glm::vec3 grab_point_{0.0f};
    float grab_radius_ = 0.1f;
    double fps_ = 0.0, frame_ms_ = 0.0;
    int screenshots_ = 0, recordings_ = 0;
    std::string last_capture_;
    std::string message_;
};

Viewer* viewer_of(GLFWwindow* w) {
    return static_cast<Viewer*>(glfwGetWindowUserPointer(w));
}

std::string Viewer::capture_path(const char* stem, const char* extension) {
    std::error_code ec;
    std::filesystem::create_directories(options_.capture_dir, ec);
    for (int k = 1;; ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "/%s_%04d.%s", stem, k, extension);
        const std::string path = options_.capture_dir + name;
        if (!std::filesystem::exists(path) && !std::filesystem::exists(path + ".part")) return path;
    }
}

void Viewer::on_key(int key, int action, int mods) {
    (void)mods;
    if (action != GLFW_PRESS) return;
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    switch (key) {
        case GLFW_KEY_F:
            view_ = RenderView::Full;
            break;
        case GLFW_KEY_N:
            view_ = RenderView::Normals;
            break;
        case GLFW_KEY_D:
            view_ = RenderView::Depth;
            break;
        case GLFW_KEY_P:
            view_ = view_ == RenderView::Speed     ? RenderView::Density
                    : view_ == RenderView::Density ? RenderView::Pressure
                                                   : RenderView::Speed;
            break;
        case GLFW_KEY_SPACE:
            runner_.set_paused(!runner_.paused());
            break;
        case GLFW_KEY_UP:
            runner_.pour();
            break;
        case GLFW_KEY_DOWN:
            runner_.drop_ball();
            break;
        case GLFW_KEY_LEFT:
        case GLFW_KEY_RIGHT:
            runner_.shake(screen_axis(key == GLFW_KEY_RIGHT ? 1.0f : -1.0f));
            break;
        case GLFW_KEY_R:
            runner_.reset();
            camera_ = home_camera_;
            break;
        case GLFW_KEY_S:
            screenshot_requested_ = true;
            break;
        case GLFW_KEY_V:
            toggle_recording();
            break;
        case GLFW_KEY_H:
            show_help_ = !show_help_;
            break;
        case GLFW_KEY_TAB:
            show_panel_ = !show_panel_;
            break;
        case GLFW_KEY_ESCAPE:
            glfwSetWindowShouldClose(window_, GLFW_TRUE);
            break;
        default:
            break;
    }
}

// The tank's axis (x or z) nearest the screen's right, times `sign`.
glm::vec3 Viewer::screen_axis(float sign) const {
    const glm::vec3 right = glm::cross(camera_.target - camera_.eye(), glm::vec3(0, 1, 0));
    if (std::abs(right.x) >= std::abs(right.z)) return {right.x >= 0.0f ? sign : -sign, 0.0f, 0.0f};
    return {0.0f, 0.0f, right.z >= 0.0f ? sign : -sign};
}

glm::vec3 Viewer::point_under_cursor(double x, double y) const {
    int w = 0, h = 0;
    glfwGetWindowSize(window_, &w, &h);
    const glm::mat4 projection = camera_.projection(float(w) / float(std::max(h, 1)));
    const glm::vec2 ndc{2.0f * float(x) / float(w) - 1.0f, 1.0f - 2.0f * float(y) / float(h)};
    const glm::vec3 eye_dir{ndc.x / projection[0][0], ndc.y / projection[1][1], -1.0f};
    const glm::vec3 dir =
        glm::normalize(glm::vec3(glm::inverse(camera_.view()) * glm::vec4(eye_dir, 0.0f)));
    // On the plane through the camera's target that faces the camera.
    const glm::vec3 eye = camera_.eye();
    const glm::vec3 normal = glm::normalize(eye - camera_.target);
    const float t =
        glm::dot(camera_.target - eye, normal) / std::min(glm::dot(dir, normal), -1e-4f);
    return eye + t * dir;
}

void Viewer::on_cursor(double x, double y) {
    const double dx = x - last_x_, dy = y - last_y_;
    last_x_ = x, last_y_ = y;
    if (ImGui::GetIO().WantCaptureMouse) return;
    int w = 0, h = 0;
    glfwGetWindowSize(window_, &w, &h);
    const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    const bool ctrl = glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                      glfwGetKey(window_, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    if (left && ctrl) {
        const glm::vec3 p = point_under_cursor(x, y);
        if (grabbing_) {
            // The water near the cursor takes up the cursor's motion: 10 cm of drag adds 1 m/s.
            // The water is simulated in a shaken tank's frame, which the renderer draws moved
            // (a snapshot before the first frame has no offset).
            runner_.push(p - front_->tank_offset, grab_radius_, 10.0f * (p - grab_point_));
        }
        grab_point_ = p;
        grabbing_ = true;
        return;
    }
    grabbing_ = false;
    if (left) camera_.orbit(-0.3f * float(dx), 0.3f * float(dy));
    if (right) camera_.pan(-float(dx) / float(std::max(h, 1)), float(dy) / float(std::max(h, 1)));
}

void Viewer::on_scroll(double dy) {
    if (ImGui::GetIO().WantCaptureMouse) return;
    camera_.zoom(std::pow(0.9f, float(dy)));
}

void Viewer::take_screenshot(int width, int height) {
    read_pixels_top_down(0, GL_BACK, 0, 0, width, height, pixels_);
    const std::string path = capture_path("screenshot", "png");
    try {
        write_png(path, pixels_.data(), width, height);
        ++screenshots_;
        last_capture_ = path;
        message_ = "screenshot " + path;
        std::printf("buoy view: screenshot %s\n", path.c_str());
        std::fflush(stdout);
    } catch (const std::runtime_error& e) {
        message_ = e.what();
        std::fprintf(stderr, "buoy view: %s\n", e.what());
    }
}

void Viewer::toggle_recording() {
    if (video_) {
        try {
            video_->close();
            message_ = "recorded " + std::to_string(video_->frames()) + " frames to " + video_path_;
            std::printf("buoy view: recording %s (%d frames)\n", video_path_.c_str(),
                        video_->frames());
            std::fflush(stdout);
            last_capture_ = video_path_;
        } catch (const std::runtime_error& e) {
            message_ = e.what();
            std::fprintf(stderr, "buoy view: %s\n", e.what());
        }
        video_.reset();
        return;
    }
    try {
        int width = 0, height = 0;
        glfwGetFramebufferSize(window_, &width, &height);
        video_path_ = capture_path("recording", "mp4");
        // H.264's 4:2:0 colour needs even sizes: the last odd row or column is left out.
        video_ = std::make_unique<VideoWriter>(video_path_, width & ~1, height & ~1, 30.0);
        ++recordings_;
        last_video_frame_ = Clock::now() - std::chrono::seconds(1);
        message_ = "recording " + video_path_;
    } catch (const std::runtime_error& e) {
        message_ = e.what();
        std::fprintf(stderr, "buoy view: %s\n", e.what());
    }
}

void Viewer::write_status(const RunnerStatus& s) {
    if (options_.status_file.empty()) return;
    nlohmann::ordered_json j;
    j["time"] = s.time;
    j["steps"] = s.steps;
    j["particles"] = s.particles;
    j["paused"] = s.paused;
    j["method"] = s.method;
    j["view"] = render_view_name(view_);
    j["real_time"] = s.real_time;
    j["sim_seconds_per_wall_second"] = s.sim_seconds_per_wall;
    j["ms_per_step"] = s.ms_per_step;
    j["fps"] = fps_;
    j["ms_per_frame"] = frame_ms_;
    j["mean_density_error"] = s.mean_density_error;
    j["screenshots"] = screenshots_;
    j["recording"] = bool(video_);
    j["help"] = show_help_;
    j["panel"] = show_panel_;
    j["last_capture"] = last_capture_;
    j["mean_speed"] = s.mean_speed;
    j["mean_velocity"] = {s.mean_velocity.x, s.mean_velocity.y, s.mean_velocity.z};
    j["camera"] = {{"yaw", camera_.yaw_degrees},
                   {"pitch", camera_.pitch_degrees},
                   {"distance", camera_.distance},
                   {"target", {camera_.target.x, camera_.target.y, camera_.target.z}}};
    nlohmann::ordered_json bodies = nlohmann::json::array();
    for (size_t k = 0; k < s.body_positions.size(); ++k) {
        const glm::vec3 p = s.body_positions[k];
        bodies.push_back({{"name", runner_.def().bodies[k].name}, {"position", {p.x, p.y, p.z}}});
    }
    j["bodies"] = bodies;
    const glm::vec3 tank = front_->tank_offset;
    j["tank_offset"] = {tank.x, tank.y, tank.z};
    j["message"] = s.message;
    try {
        write_file_atomically(options_.status_file, j.dump(2) + "\n");
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "buoy view: %s\n", e.what());
        options_.status_file.clear();
    }
}

void Viewer::draw_panel(const RunnerStatus& s) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(440, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("Buoy", &show_panel_);
    ImGui::PushItemWidth(-ImGui::GetFontSize() * 12.0f);  // room for the longest label
    ImGui::Text("%zu particles, t = %.2f s", s.particles, s.time);
    ImGui::Text("%.0f fps, %.1f ms per frame", fps_, frame_ms_);
    ImGui::Text("%.2f ms per step (%s)", s.ms_per_step, s.method.c_str());
    ImGui::Text("%.3f simulated s per wall s", s.sim_seconds_per_wall);
    if (s.paused)
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.2f, 1.0f), "paused (Space resumes)");
    else if (s.real_time)
        ImGui::TextColored(ImVec4(0.4f, 1.0f, 0.4f, 1.0f), "real time");
    else
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.3f, 1.0f),
                           "slower than real time: as fast as it can");
    ImGui::Text("density error %.3f %%", 100.0 * s.mean_density_error);
    ImGui::Separator();

    static const char* views[] = {"full", "normals", "depth", "speed", "density", "pressure"};
    int view = int(view_);
    if (ImGui::Combo("view", &view, views, IM_ARRAYSIZE(views))) view_ = RenderView(view);
    static const char* methods[] = {"wcsph", "dfsph"};
    int method = s.method == "dfsph" ? 1 : 0;
    if (ImGui::Combo("solver", &method, methods, IM_ARRAYSIZE(methods)))
        runner_.set_method(methods[method]);
    LiveSettings live = runner_.live();
    bool changed = false;
    changed |= ImGui::SliderFloat("viscosity [Pa s]", &live.viscosity, 0.0f, 2.0f, "%.4f",
                                  ImGuiSliderFlags_Logarithmic);
    // The models by their scene-file names; Akinci's coefficient is its gamma.
    int model = int(live.tension_model);
    if (ImGui::Combo("surface tension model", &model, kSurfaceTensionModelNames.data(),
                     int(kSurfaceTensionModelNames.size()))) {
        live.tension_model = SurfaceTensionModel(model);
        changed = true;
    }
    const bool akinci = live.tension_model == SurfaceTensionModel::Akinci2013;
    changed |= ImGui::SliderFloat(akinci ? "cohesion gamma" : "surface tension [N/m]",
                                  &live.surface_tension, 0.0f, akinci ? 20.0f : 1.0f, "%.4f",
                                  ImGuiSliderFlags_Logarithmic);
    if (akinci)
        changed |= ImGui::SliderFloat("adhesion beta", &live.adhesion, 0.0f, 100.0f, "%.2f",
                                      ImGuiSliderFlags_Logarithmic);
    float dt_ms = live.max_time_step * 1000.0f;
    if (ImGui::SliderFloat("max time step [ms]", &dt_ms, 0.05f, 10.0f, "%.2f",
                           ImGuiSliderFlags_Logarithmic)) {
        live.max_time_step = dt_ms / 1000.0f;
        changed = true;
    }
    if (changed) runner_.set_live(live);
    ImGui::Separator();
    if (ImGui::Button(s.paused ? "Resume" : "Pause")) runner_.set_paused(!s.paused);
    ImGui::SameLine();
    if (ImGui::Button("Pour")) runner_.pour();
    ImGui::SameLine();
    if (ImGui::Button("Drop ball")) runner_.drop_ball();
    ImGui::SameLine();
    if (ImGui::Button("Shake")) runner_.shake(screen_axis(1.0f));
    ImGui::SameLine();
    if (ImGui::Button("Reset")) runner_.reset();
    if (ImGui::Button("Screenshot")) screenshot_requested_ = true;
    ImGui::SameLine();
    if (ImGui::Button(video_ ? "Stop recording" : "Record")) toggle_recording();
    ImGui::SameLine();
    if (ImGui::Button("Help")) show_help_ = !show_help_;
    if (video_)
        ImGui::TextColored(ImVec4(1.0f, 0.3f, 0.3f, 1.0f), "recording %s", video_path_.c_str());
    if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
    if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
    ImGui::PopItemWidth();
    ImGui::End();
}

void Viewer::draw_help() {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(viewport->Size.x * 0.5f, viewport->Size.y * 0.5f),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::Begin("Keys", &show_help_, ImGuiWindowFlags_AlwaysAutoResize);
    if (ImGui::BeginTable("keys", 2)) {
        for (const auto& row : kHelp) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(row[0]);
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(row[1]);
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

ViewerExit Viewer::loop() {
    Clock::time_point last_frame = Clock::now(),
                      last_status = Clock::now() - std::chrono::seconds(1);
    while (!glfwWindowShouldClose(window_)) {
        const Clock::time_point frame_start = Clock::now();
        glfwPollEvents();
        const RunnerStatus status = runner_.status();
        if (runner_.take_snapshot(front_)) {
            renderer_.upload(*front_);
            have_frame_ = true;
        }
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        if (w <= 0 || h <= 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        if (have_frame_) renderer_.render(camera_, view_, w, h, 0);
        if (options_.screenshot_after && !quit_after_screenshot_ &&
            status.time >= *options_.screenshot_after &&
            front_->time >= *options_.screenshot_after) {
            screenshot_requested_ = true;
            quit_after_screenshot_ = true;
        }
        // Captures show the view without the panel.
        if (screenshot_requested_ && have_frame_) {
            screenshot_requested_ = false;
            take_screenshot(w, h);
            if (quit_after_screenshot_) glfwSetWindowShouldClose(window_, GLFW_TRUE);
        }
        if (video_ && have_frame_ &&
            Clock::now() - last_video_frame_ >= std::chrono::microseconds(33333)) {
            last_video_frame_ = Clock::now();
            const int vw = w & ~1, vh = h & ~1;
            read_pixels_top_down(0, GL_BACK, 0, h - vh, vw, vh, pixels_);
            try {
                video_->add_frame(pixels_.data());
            } catch (const std::runtime_error& e) {
                message_ = e.what();
                video_.reset();
            }
        }

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        if (show_panel_) draw_panel(status);
        if (show_help_) draw_help();
        ImGui::Render();
        glViewport(0, 0, w, h);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glfwSwapBuffers(window_);

        const auto now = Clock::now();
        const double ms = std::chrono::duration<double, std::milli>(now - last_frame).count();
        last_frame = now;
        frame_ms_ = frame_ms_ > 0 ? 0.9 * frame_ms_ + 0.1 * ms : ms;
        fps_ = frame_ms_ > 0 ? 1000.0 / frame_ms_ : 0.0;
        if (now - last_status >= std::chrono::milliseconds(250)) {
            last_status = now;
            write_status(status);
        }
        // At most about 60 frames per second: the solver needs the cores more.
        std::this_thread::sleep_until(frame_start + std::chrono::milliseconds(16));
    }
    if (video_) toggle_recording();  // finish the file
    write_status(runner_.status());
    return ViewerExit::Closed;
}

}  // namespace

ViewerExit run_viewer(const WorldDef& def, const ViewerOptions& options) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland)) {
        std::fprintf(stderr,
                     "buoy view: no display (DISPLAY is not set); render offscreen instead: "
                     "buoy run %s --render out.mp4\n",
                     options.scene.c_str());
        return ViewerExit::Failed;
    }
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        std::fprintf(stderr,
                     "buoy view: cannot open the display %s: %s; render offscreen instead: "
                     "buoy run %s --render out.mp4\n",
                     display ? display : "", g_glfw_error.c_str(), options.scene.c_str());
        return ViewerExit::Failed;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    glfwWindowHintString(GLFW_X11_CLASS_NAME, "buoy");
    glfwWindowHintString(GLFW_X11_INSTANCE_NAME, "buoy");
    GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Buoy", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "buoy view: cannot open an OpenGL 3.3 window: %s\n",
                     g_glfw_error.c_str());
        glfwTerminate();
        return ViewerExit::Failed;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);

    ViewerExit code = ViewerExit::Closed;
    try {
        SimulationRunner runner(def, options.execution);
        runner.set_paused(options.paused);
        // The panel shows it too (SimulationRunner); as `buoy run` does, on stderr.
        if (!runner.start_warning().empty())
            std::fprintf(stderr, "buoy: warning: %s: %s\n", options.scene.c_str(),
                         runner.start_warning().c_str());
        Viewer viewer(options, window, runner);
        glfwSetWindowUserPointer(window, &viewer);
        // Ours first: ImGui's backend calls the callbacks it finds installed.
        glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
            viewer_of(w)->on_key(key, action, mods);
        });
        glfwSetCursorPosCallback(
            window, [](GLFWwindow* w, double x, double y) { viewer_of(w)->on_cursor(x, y); });
        glfwSetScrollCallback(
            window, [](GLFWwindow* w, double, double dy) { viewer_of(w)->on_scroll(dy); });
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
        float xscale = 1.0f, yscale = 1.0f;
        glfwGetWindowContentScale(window, &xscale, &yscale);
        ImGui::GetIO().FontGlobalScale = std::max(1.0f, yscale);
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 330");
        code = viewer.loop();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        glfwSetWindowUserPointer(window, nullptr);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "buoy: %s\n", e.what());
        code = ViewerExit::BadScene;
    } catch (const RenderError& e) {
        std::fprintf(stderr, "buoy view: %s\n", e.what());
        code = ViewerExit::Failed;
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return code;
}

}  // namespace buoy
