// The public World (buoy/world.hpp): the core's Simulation with options of its own.
#include "buoy/world.hpp"

#include <algorithm>

#include "base/available_memory.hpp"
#include "bodies/equilibrium.hpp"
#include "sim/advance.hpp"
#include "sim/body_draft.hpp"
#include "sim/scene_limits.hpp"
#include "sim/simulation.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

ExecutionOptions execution_options(const WorldOptions& options) {
    const std::optional<SimdChoice> simd = parse_simd_choice(options.simd);
    if (!simd)
        throw SceneError("WorldOptions.simd: '" + options.simd +
                         "' is not one of: " + simd_choices());
    if (options.threads < 0)
        throw SceneError("WorldOptions.threads: " + std::to_string(options.threads) +
                         " (0 for the default, or a count of threads)");
    if (options.memory_budget_bytes && !(*options.memory_budget_bytes > 0.0))
        throw SceneError("WorldOptions.memory_budget_bytes: " +
                         std::to_string(*options.memory_budget_bytes) + " (must be above 0)");
    if (options.parts < 1 || options.part < 0 || options.part >= options.parts)
        throw SceneError("WorldOptions.part, parts: " + std::to_string(options.part) + " of " +
                         std::to_string(options.parts) + " (parts at least 1, part from 0 to " +
                         "parts - 1)");
    ExecutionOptions execution;
    execution.part = options.part, execution.parts = options.parts;
    execution.threads = options.threads;
    execution.simd = *simd;
    execution.memory_budget_bytes = options.memory_budget_bytes;
    return execution;
}

void check_body_index(const Simulation& simulation, size_t index) {
    if (index >= simulation.bodies().size())
        throw std::out_of_range("body " + std::to_string(index) + " of " +
                                std::to_string(simulation.bodies().size()));
}

template <class T, class A>
std::span<const T> view(const std::vector<T, A>& v) {
    return {v.data(), v.size()};
}

}  // namespace

double available_memory_bytes() {
    return available_memory_under("").value_or(physical_memory_bytes());
}

std::vector<std::string> simd_paths() {
    std::vector<std::string> paths = {"scalar", "auto"};
    for (int64_t target : simd_targets()) paths.push_back(simd_target_name(target));
    return paths;
}

World::World(const WorldDef& scene, const WorldOptions& options)
    : simulation_(std::make_unique<Simulation>(scene, execution_options(options))),
      options_(options) {}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step() {
    simulation_->step();
}

bool World::advance_to(double t, const StepCallback& after_step) {
    return buoy::advance_to(*simulation_, t, [&] { return !after_step || after_step(*this); });
}

bool World::advance(double seconds, const StepCallback& after_step) {
    return advance_to(simulation_->time() + seconds, after_step);
}

void World::refresh() {
    simulation_->refresh();
}

double World::time() const {
    return simulation_->time();
}
double World::last_time_step() const {
    return simulation_->last_time_step();
}
const WorldDef& World::scene() const {
    return simulation_->def();
}
const WorldOptions& World::options() const {
    return options_;
}
std::string World::simd() const {
    return simulation_->options().simd.name();
}

size_t World::size() const {
    return simulation_->fluid().size();
}
std::span<const float> World::x() const {
    return view(simulation_->fluid().x);
}
std::span<const float> World::y() const {
    return view(simulation_->fluid().y);
}
std::span<const float> World::z() const {
    return view(simulation_->fluid().z);
}
std::span<const float> World::vx() const {
    return view(simulation_->fluid().vx);
}
std::span<const float> World::vy() const {
    return view(simulation_->fluid().vy);
}
std::span<const float> World::vz() const {
    return view(simulation_->fluid().vz);
}
std::span<const float> World::density() const {
    return view(simulation_->fluid().density);
}
std::span<const float> World::pressure() const {
    return view(simulation_->fluid().pressure);
}
std::span<const uint32_t> World::ids() const {
    return view(simulation_->fluid().id);
}
float World::particle_mass() const {
    return simulation_->fluid().mass;
}
void World::keep_arrays_in_place(bool on) {
    simulation_->set_arrays_in_place(on);
}
size_t World::particle_capacity() const {
    const FluidState& f = simulation_->fluid();
    size_t capacity = f.x.capacity();
    for (const ParticleFloats* a : {&f.y, &f.z, &f.vx, &f.vy, &f.vz, &f.density, &f.pressure})
        capacity = std::min(capacity, a->capacity());
    return std::min(capacity, f.id.capacity());
}
size_t World::wall_particles() const {
    return simulation_->boundary().size();
}

size_t World::body_count() const {
    return simulation_->bodies().size();
}

BodyView World::body(size_t index) {
    check_body_index(*simulation_, index);
    const RigidBodies& bodies = simulation_->bodies();
    const BodyDef& def = bodies.def(index);
    const BodyState& state = bodies.state(index);
    BodyView b;
    b.name = def.name;
    b.position = state.position;
    b.orientation = state.orientation;
    b.velocity = state.velocity;
    b.angular_velocity = state.angular_velocity;
    b.fluid_force = bodies.fluid_force(index);
    b.fluid_torque = bodies.fluid_torque(index);
    b.mass = bodies.mass(index);
    b.draft = body_draft(*simulation_, index);
    b.archimedes_draft = floating_draft(def, simulation_->params().rest_density);
    return b;
}

std::vector<BodyView> World::bodies() {
    std::vector<BodyView> all;
    for (size_t k = 0; k < body_count(); ++k) all.push_back(body(k));
    return all;
}

std::vector<ProbeValue> World::probes() {
    const std::vector<double> values = simulation_->probe_values();
    const std::vector<ProbeDef>& defs = simulation_->def().probes;
    std::vector<ProbeValue> probes;
    for (size_t k = 0; k < defs.size(); ++k)
        probes.push_back({defs[k].name, defs[k].type, values[k]});
    return probes;
}

RunStats World::stats() const {
    const RunStatistics& s = simulation_->stats();
    RunStats r;
    r.steps = s.steps;
    r.particles_lost = s.particles_lost;
    const double evaluations = double(s.density_evaluations);
    if (evaluations > 0.0) {
        r.mean_neighbours = s.sum_mean_neighbours / evaluations;
        r.mean_density_error = s.sum_mean_density_error / evaluations;
    }
    r.max_density_error = s.max_density_error;
    if (s.steps > 0) r.time_step_min = s.dt_min, r.time_step_max = s.dt_max;
    r.density_iterations = s.density_iterations;
    r.divergence_iterations = s.divergence_iterations;
    r.container_impulse = s.container_impulse;
    return r;
}

void World::set_viscosity(float mu) {
    simulation_->set_viscosity(mu);
}
void World::set_surface_tension(float sigma) {
    simulation_->set_surface_tension(sigma);
}
void World::set_surface_tension_model(SurfaceTensionModel model) {
    simulation_->set_surface_tension_model(model);
}
void World::set_adhesion(float beta) {
    simulation_->set_adhesion(beta);
}
void World::set_max_time_step(float dt) {
    simulation_->set_max_time_step(dt);
}
void World::pour(long particles) {
    simulation_->pour(pour_nozzle(simulation_->def()), particles);
}
void World::pour(long particles, const EmitterDef& nozzle) {
    simulation_->pour(nozzle, particles);
}
void World::drop_body(size_t index, glm::vec3 position) {
    check_body_index(*simulation_, index);
    simulation_->drop_body(index, position);
}
void World::push_fluid(glm::vec3 centre, float radius, glm::vec3 velocity_change) {
    simulation_->push_fluid(centre, radius, velocity_change);
}
void World::shake_tank(const TankMotionDef& motion) {
    simulation_->shake_tank(motion);
}

std::string World::save_state() const {
    return simulation_->save_state();
}
void World::restore_state(const std::string& bytes) {
    simulation_->restore_state(bytes);
}

Simulation& World::simulation() {
    return *simulation_;
}
const Simulation& World::simulation() const {
    return *simulation_;
}

}  // namespace buoy
