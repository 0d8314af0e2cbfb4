#pragma once
// The viewer's solver thread: owns the Simulation, steps it in real time when it can (as fast as
// it can otherwise), applies the controls between steps and publishes snapshots through a
// triple buffer, so that drawing never waits for a step and a step never waits for drawing.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <glm/vec3.hpp>

#include "buoy/scene.hpp"
#include "render/frame_snapshot.hpp"
#include "sim/simulation.hpp"

namespace buoy {

class Simulation;

// The parameters the panel's sliders change, live.
struct LiveSettings {
    float viscosity = 0.0f;        // [Pa s]
    float surface_tension = 0.0f;  // sigma [N/m], or Akinci's gamma
    float max_time_step = 0.001f;  // [s]
    SurfaceTensionModel tension_model = SurfaceTensionModel::Muller2003;
    float adhesion = 0.0f;  // Akinci's beta of the walls
};

struct RunnerStatus {
    bool paused = false;
    bool real_time = true;            // keeping up with the wall clock
    double sim_seconds_per_wall = 0;  // over the last second
    double ms_per_step = 0;           // wall time of one step, over the last second
    double time = 0;
    long steps = 0;
    size_t particles = 0;
    double mean_density_error = 0;
    double mean_speed = 0;        // of the fluid particles [m/s]
    glm::dvec3 mean_velocity{0};  // of the fluid particles [m/s]
    std::string method;
    std::string message;  // the last event: a blow-up, "no body to drop", ...
    std::vector<glm::vec3> body_positions;
};

class SimulationRunner {
  public:
    // Builds the world (throws SceneError) and starts the solver thread.
    SimulationRunner(const WorldDef& def, const ExecutionOptions& execution);
    ~SimulationRunner();
    SimulationRunner(const SimulationRunner&) = delete;
    SimulationRunner& operator=(const SimulationRunner&) = delete;

    // Controls: thread-safe, applied by the solver thread before its next step.
    void set_paused(bool paused);
    bool paused() const { return paused_.load(); }
    void pour();       // a burst from the scene's first emitter, or from above the tank
    void drop_ball();  // the first dynamic body, released from above the water
    void reset();      // the scene as it started, with the current settings and method
    void set_method(const std::string& method);  // "wcsph" or "dfsph": resets
    void set_live(const LiveSettings& settings);
    LiveSettings live() const;
    void push(glm::vec3 centre, float radius, glm::vec3 velocity_change);
    // One period of the tank's first sloshing mode along `axis` (x or z, either sign), with an
    // amplitude A of 4 % of the tank's length along it (it swings out 2 A and back); refused
    // while the tank still moves or before the scene's own motion has started.
    void shake(glm::vec3 axis);

    // Swaps the newest published snapshot into `front` if there is one newer than the last
    // taken; returns whether it did.
    bool take_snapshot(std::unique_ptr<FrameSnapshot>& front);
    RunnerStatus status() const;
    // tiny_time_step_warning for the scene ("" when its steps are not tiny); the status's
    // first message shows it too.
    const std::string& start_warning() const { return start_warning_; }
    const WorldDef& def() const { return def_; }

  private:
    void run();
    void apply_commands();
    void publish();
    void rebuild();
    void apply(const LiveSettings& settings);  // onto the world, from its next step
    std::string shake_tank(glm::vec3 axis);    // returns the status message

    WorldDef def_;
    std::string start_warning_;
    std::unique_ptr<Simulation> world_;
    std::thread thread_;
    std::atomic<bool> stop_{false}, paused_{false};

    mutable std::mutex commands_mutex_;
    struct Commands {
        int pours = 0;
        bool drop = false, reset = false, settings_changed = false;
        std::string method;
        LiveSettings settings;
        bool push = false;
        glm::vec3 push_centre{0.0f}, push_velocity{0.0f};
        float push_radius = 0.0f;
        bool shake = false;
        glm::vec3 shake_axis{1.0f, 0.0f, 0.0f};
    } commands_;
    LiveSettings settings_;  // as last requested

    // Triple buffer: the solver fills back_, swaps it with middle_; the renderer swaps
    // middle_ with its own front.
    std::unique_ptr<FrameSnapshot> back_, middle_;
    bool middle_is_new_ = false;
    std::mutex snapshot_mutex_;

    mutable std::mutex status_mutex_;
    RunnerStatus status_;
};

}  // namespace buoy
