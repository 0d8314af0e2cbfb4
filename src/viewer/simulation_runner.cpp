#include "viewer/simulation_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <utility>

#include <glm/geometric.hpp>

#include "boundary/tank_motion.hpp"
#include "buoy/scene.hpp"
#include "render/frame_snapshot.hpp"
#include "sim/simulation.hpp"
#include "sph/time_step.hpp"

namespace buoy {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Particles one press of Up pours.
constexpr long kPourBudget = 1000;

}  // namespace

SimulationRunner::SimulationRunner(const WorldDef& def, const ExecutionOptions& execution)
    : def_(def),
      world_(std::make_unique<Simulation>(def, execution)),
      back_(std::make_unique<FrameSnapshot>()),
      middle_(std::make_unique<FrameSnapshot>()) {
    settings_ = {world_->params().viscosity, world_->params().surface_tension,
                 def.solver.time_step_max, world_->params().tension_model,
                 world_->params().adhesion};
    // The panel's first message: the view would otherwise just seem frozen.
    start_warning_ = tiny_time_step_warning(def.solver, world_->params());
    if (!start_warning_.empty()) status_.message = "warning: " + start_warning_;
    publish();
    thread_ = std::thread([this] { run(); });
}

SimulationRunner::~SimulationRunner() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
}

void SimulationRunner::set_paused(bool paused) {
    paused_ = paused;
}

void SimulationRunner::pour() {
    std::lock_guard lock(commands_mutex_);
    ++commands_.pours;
}

void SimulationRunner::drop_ball() {
    std::lock_guard lock(commands_mutex_);
    commands_.drop = true;
}

void SimulationRunner::reset() {
    std::lock_guard lock(commands_mutex_);
    commands_.reset = true;
}

void SimulationRunner::set_method(const std::string& method) {
    std::lock_guard lock(commands_mutex_);
    commands_.method = method;
    commands_.reset = true;
}

void SimulationRunner::set_live(const LiveSettings& settings) {
    std::lock_guard lock(commands_mutex_);
    commands_.settings = settings;
    commands_.settings_changed = true;
    settings_ = settings;
}

LiveSettings SimulationRunner::live() const {
    std::lock_guard lock(commands_mutex_);
    return settings_;
}

void SimulationRunner::shake(glm::vec3 axis) {
    std::lock_guard lock(commands_mutex_);
    commands_.shake = true;
    commands_.shake_axis = axis;
}

std::string SimulationRunner::shake_tank(glm::vec3 axis) {
    const double t = world_->time();
    const std::optional<TankMotionDef>& now = world_->def().container.motion;
    if (now && (tank_shaking(*now, t) || glm::length(tank_displacement(*now, t)) > 1e-9))
        return "the tank is still moving: no second shake";
    if (now && t < now->start) return "the scene shakes the tank later: no shake of its own";
    // The first mode at the water's mean depth over the floor, from its volume (s^3 a
    // particle); one period of it builds the largest waves one period can.
    const Aabb& tank = def_.container.box;
    const glm::vec3 e = tank.extent();
    const float s = world_->params().spacing;
    const double length = glm::dot(glm::abs(axis), e);
    const double depth = std::clamp(double(world_->fluid().size()) * s * s * s / (e.x * e.z),
                                    double(s), double(e.y));
    const double g = glm::length(glm::dvec3(def_.solver.gravity));
    TankMotionDef m;
    m.axis = glm::normalize(glm::dvec3(axis));
    m.frequency = g > 0.0 ? first_sloshing_frequency(length, depth, g) : 1.0;
    m.amplitude = 0.04 * length;
    m.start = t;
    m.cycles = 1.0;
    world_->shake_tank(m);
    char text[128];
    std::snprintf(text, sizeof text, "shaking the tank: %.1f cm out and back at %.2f Hz",
                  200.0 * m.amplitude, m.frequency);
    return text;
}

void SimulationRunner::push(glm::vec3 centre, float radius, glm::vec3 velocity_change) {
    std::lock_guard lock(commands_mutex_);
    if (commands_.push) {
        commands_.push_velocity += velocity_change;  // several drags before the next step
    } else {
        commands_.push = true;
        commands_.push_velocity = velocity_change;
    }
    commands_.push_centre = centre;
    commands_.push_radius = radius;
}

bool SimulationRunner::take_snapshot(std::unique_ptr<FrameSnapshot>& front) {
    std::lock_guard lock(snapshot_mutex_);
    if (!middle_is_new_) return false;
    std::swap(front, middle_);
    if (!middle_) middle_ = std::make_unique<FrameSnapshot>();
    middle_is_new_ = false;
    return true;
}

RunnerStatus SimulationRunner::status() const {
    std::lock_guard lock(status_mutex_);
    RunnerStatus s = status_;
    s.paused = paused_.load();
    return s;
}

void SimulationRunner::publish() {
    capture_snapshot(*world_, *back_);
    const FluidState& f = world_->fluid();
    double speed_sum = 0.0;
    glm::dvec3 velocity_sum{0.0};
    for (size_t i = 0; i < f.size(); ++i) {
        speed_sum += double(back_->particles[i * FrameSnapshot::kFloatsPerParticle + 3]);
        velocity_sum += glm::dvec3(f.vx[i], f.vy[i], f.vz[i]);
    }
    const double inv_n = f.size() ? 1.0 / double(f.size()) : 0.0;
    {
        std::lock_guard lock(snapshot_mutex_);
        std::swap(back_, middle_);
        middle_is_new_ = true;
    }
    std::lock_guard lock(status_mutex_);
    status_.time = world_->time();
    status_.steps = world_->stats().steps;
    status_.particles = world_->fluid().size();
    status_.mean_density_error = world_->stats().last_density.mean_density_error;
    status_.mean_speed = speed_sum * inv_n;
    status_.mean_velocity = velocity_sum * inv_n;
    status_.method = world_->def().solver.method;
    status_.body_positions.clear();
    for (size_t k = 0; k < world_->bodies().size(); ++k)
        status_.body_positions.push_back(world_->bodies().state(k).position);
}

void SimulationRunner::rebuild() {
    world_ = std::make_unique<Simulation>(def_, world_->options());
    apply(settings_);
}

void SimulationRunner::apply(const LiveSettings& settings) {
    world_->set_viscosity(settings.viscosity);
    world_->set_surface_tension_model(settings.tension_model);
    world_->set_surface_tension(settings.surface_tension);
    world_->set_adhesion(settings.adhesion);
    world_->set_max_time_step(settings.max_time_step);
}

void SimulationRunner::apply_commands() {
    Commands c;
    {
        std::lock_guard lock(commands_mutex_);
        c = std::exchange(commands_, Commands{});
    }
    std::string message;
    if (!c.method.empty()) def_.solver.method = c.method;
    if (c.settings_changed) {
        apply(c.settings);
    }
    if (c.reset) {
        rebuild();
        message = "reset";
    }
    const Aabb& tank = def_.container.box;
    const float s = world_->params().spacing;
    if (c.pours > 0) {
        // From the scene's first emitter, or else a nozzle above the tank's centre.
        world_->pour(pour_nozzle(def_), kPourBudget * c.pours);
        message = "pouring " + std::to_string(kPourBudget * c.pours) + " particles";
    }
    if (c.drop) {
        size_t body = world_->bodies().size();
        for (size_t k = 0; k < world_->bodies().size(); ++k)
            if (world_->bodies().def(k).dynamic) {
                body = k;
                break;
            }
        if (body == world_->bodies().size()) {
            message = "no dynamic body to drop";
        } else {
            const BodyState& b = world_->bodies().state(body);
            const float r = world_->bodies().def(body).bounding_radius();
            const float top = tank.max.y - r - 2.0f * s;
            world_->drop_body(body, {b.position.x, std::max(top, b.position.y), b.position.z});
            message = "dropped " + world_->bodies().def(body).name;
        }
    }
    if (c.push) world_->push_fluid(c.push_centre, c.push_radius, c.push_velocity);
    if (c.shake) message = shake_tank(c.shake_axis);
    if (!message.empty()) {
        std::lock_guard lock(status_mutex_);
        status_.message = message;
    }
    if (c.reset || c.pours || c.drop || c.push || c.shake) publish();
}

void SimulationRunner::run() {
    // Real-time pacing: the simulated clock follows the wall clock from an anchor, re-set
    // after a pause or whenever the solver falls behind.
    Clock::time_point anchor_wall = Clock::now(), last_publish = Clock::now();
    double anchor_sim = world_->time();
    bool behind = false;
    std::deque<std::pair<double, double>> recent;  // (wall, sim) samples of the last second
    double step_ms_average = 0.0;
    const Clock::time_point start = Clock::now();
    long published_steps = -1;  // the world's step count at the last publish
    while (!stop_) {
        apply_commands();
        if (paused_) {
            // The last steps before the pause may not have been published yet (publishing
            // runs at most 60 times a second): show the state that is paused, not an older one.
            if (world_->stats().steps != published_steps) {
                publish();
                published_steps = world_->stats().steps;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            anchor_wall = Clock::now();
            anchor_sim = world_->time();
            recent.clear();
            continue;
        }
        const double ahead = (world_->time() - anchor_sim) - seconds_since(anchor_wall);
        if (ahead > 0.0) {
            behind = false;
            std::this_thread::sleep_for(std::chrono::duration<double>(std::min(ahead, 0.005)));
            continue;
        }
        if (ahead < -0.1) {
            behind = true;
            anchor_wall = Clock::now();
            anchor_sim = world_->time();
        }
        const Clock::time_point step_start = Clock::now();
        try {
            world_->step();
        } catch (const SimulationError& e) {
            paused_ = true;
            std::lock_guard lock(status_mutex_);
            status_.message = std::string("blew up: ") + e.what() + " (R resets)";
            continue;
        }
        const double step_ms = 1000.0 * seconds_since(step_start);
        step_ms_average = step_ms_average > 0.0 ? 0.95 * step_ms_average + 0.05 * step_ms : step_ms;
        const double now = seconds_since(start);
        recent.emplace_back(now, world_->time());
        while (recent.size() > 2 && now - recent.front().first > 1.0) recent.pop_front();
        if (seconds_since(last_publish) >= 1.0 / 60.0) {
            last_publish = Clock::now();
            publish();
            published_steps = world_->stats().steps;
            std::lock_guard lock(status_mutex_);
            status_.real_time = !behind;
            if (recent.size() >= 2) {
                const double wall = recent.back().first - recent.front().first;
                status_.sim_seconds_per_wall =
                    wall > 0 ? (recent.back().second - recent.front().second) / wall : 0.0;
            }
            status_.ms_per_step = step_ms_average;
        }
    }
}

}  // namespace buoy
