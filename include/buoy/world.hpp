#pragma once
// Buoy's public API: a World, the simulation of one scene (buoy/scene.hpp), with options of
// its own, stepped or advanced to a time, its particle arrays viewed in place, its bodies,
// probes and statistics read, and the live controls the viewer uses.
//
//     #include <buoy/buoy.hpp>
//     buoy::WorldOptions options;
//     options.threads = 2;
//     buoy::World world(buoy::load_scene("scenes/ball_drop.json"), options);
//     world.advance_to(1.0);
//     std::span<const float> y = world.y();  // the particles' heights, as the world holds them
//
// A World is not thread-safe: call one world from one thread at a time. Two worlds may run
// side by side on two threads, each with its own options: nothing here is process-wide (the
// library reads no environment variable and sets no global state; a world's thread count
// holds for its own calls on the calling thread, and its SIMD path is its own).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

class Simulation;  // the core's world, behind this one

struct WorldOptions {
    int threads = 0;  // OpenMP threads of the world's parallel work; 0: the caller's default
    // The neighbour sums: "scalar" (the reference loops), "auto" (the best SIMD target this
    // CPU runs) or a target's name from simd_paths().
    std::string simd = "auto";
    // Bytes the world may hold: a scene that needs more is refused with a SceneError naming
    // solver.particle_spacing. Unset: the machine's physical memory (available_memory_bytes()
    // gives what is free now, as the `buoy` command uses).
    std::optional<double> memory_budget_bytes;
    // Part `part` of a world split over `parts` processes (buoy/parallel.hpp): the world makes
    // only its share of the fluid (the cells whose key mod `parts` is `part`, with the ids one
    // process gives them) and weighs only a process's share against the memory budget; it is
    // to be handed before its first step to a SplitWorld over `parts` processes whose rank is
    // `part`, so that no process holds the whole world. The default, 0 of 1: the whole world.
    int part = 0, parts = 1;
};

// The values WorldOptions::simd accepts on this machine: "scalar", "auto", then its SIMD
// targets, best first ("avx3", "avx2", "sse4", "emu128", ...).
std::vector<std::string> simd_paths();
// Bytes of memory the process can count on now: the lower of the kernel's MemAvailable and
// what its control group (a container's limit, cgroup v1 or v2) leaves; else the physical
// memory.
double available_memory_bytes();

// A rigid body of the scene, as of the world's present time.
struct BodyView {
    std::string name;
    glm::vec3 position{0.0f};  // centre of mass [m]
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 velocity{0.0f};          // [m/s]
    glm::vec3 angular_velocity{0.0f};  // [rad/s]
    glm::dvec3 fluid_force{0.0};       // the fluid's force in the last step [N]
    glm::dvec3 fluid_torque{0.0};      // and its torque about the centre [N m]
    double mass = 0.0;                 // [kg]
    // The free surface beside the body minus its lowest point [m]; and where Archimedes puts
    // it for a body lighter than the fluid (a sphere, or an upright box), else none.
    double draft = 0.0;
    std::optional<double> archimedes_draft;
};

// A probe of the scene (docs/scene-format.md, "probes").
struct ProbeValue {
    std::string name;
    ProbeType type = ProbeType::Height;
    double value = 0.0;  // the free surface's height [m], or the pressure [Pa]
};

// What the run has done so far.
struct RunStats {
    long steps = 0;
    long particles_lost = 0;  // left the domain above an open top, and were removed
    double mean_neighbours = 0.0;
    double mean_density_error = 0.0;  // mean over the density evaluations of mean |rho/rho0 - 1|
    double max_density_error = 0.0;
    double time_step_min = 0.0, time_step_max = 0.0;  // [s]; 0 before the first step
    // DFSPH: the solvers' iterations, summed over the steps.
    long density_iterations = 0;
    long divergence_iterations = 0;
    glm::dvec3 container_impulse{0.0};  // the fluid's impulse on the walls and obstacles [N s]
};

class World {
  public:
    // Called after each step of advance_to; returning false stops the run there.
    using StepCallback = std::function<bool(const World&)>;

    // Builds the world: its walls, fluid blocks and bodies. Throws SceneError when the scene
    // cannot be built (too many particles for the memory budget, values out of range) or an
    // option is not valid (WorldOptions::simd not one of simd_paths()).
    explicit World(const WorldDef& scene, const WorldOptions& options = {});
    ~World();
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;

    // One time step: as long as the solver's CFL bound and solver.time_step allow. Throws
    // SimulationError when the run diverges (the world then holds the diverged state, to
    // look at, not to step on).
    void step();
    // Steps until time t, the last step shortened to end on it; after_step after each step,
    // and a false from it stops there. Returns whether t was reached.
    bool advance_to(double t, const StepCallback& after_step = {});
    // advance_to(time() + seconds).
    bool advance(double seconds, const StepCallback& after_step = {});
    // Re-sorts the particles by cell and recomputes density and pressure for their present
    // positions (the next step reuses this work): the arrays are then all of one state.
    void refresh();

    double time() const;
    double last_time_step() const;
    const WorldDef& scene() const;
    const WorldOptions& options() const;
    // The SIMD path the world runs ("scalar" or a target's name).
    std::string simd() const;

    // The fluid particles, as the world stores them: one array per component, in the
    // world's present order (each step re-sorts them by grid cell; ids() follows a particle).
    // Positions and velocities are the last step's; density and pressure were computed at
    // its start, for the positions it started from (refresh() makes them the present ones).
    // A span stays valid until the next call that changes the world (step, advance_to,
    // refresh, restore_state, pour and the other live controls, the probes and bodies, which
    // refresh): each re-sort swaps the arrays with scratch buffers that the next step
    // overwrites, and new particles may move them. Take them again after such a call, or keep
    // the arrays in place.
    size_t size() const;
    std::span<const float> x() const;
    std::span<const float> y() const;
    std::span<const float> z() const;
    std::span<const float> vx() const;
    std::span<const float> vy() const;
    std::span<const float> vz() const;
    std::span<const float> density() const;   // [kg/m^3]
    std::span<const float> pressure() const;  // [Pa]
    std::span<const uint32_t> ids() const;    // each particle's own number, for ever
    float particle_mass() const;              // [kg], the same for every particle
    // On: each re-sort copies the sorted particles back into the same arrays instead of
    // swapping them with scratch buffers (a pass over 28 bytes a particle), so a span taken
    // before a step shows the state after it: its first size() particles, size() as when it
    // was taken. New particles still move the arrays when more come than they have room for
    // (particle_capacity(): the scene's blocks and its nozzles' budgets; pour() adds more).
    void keep_arrays_in_place(bool on);
    size_t particle_capacity() const;
    size_t wall_particles() const;  // the container's and obstacles' samples

    // The bodies, in the scene's order (these refresh the world to measure the drafts).
    size_t body_count() const;
    BodyView body(size_t index);
    std::vector<BodyView> bodies();
    // The probes' values now (refreshes the world).
    std::vector<ProbeValue> probes();
    RunStats stats() const;

    // Live controls, in effect from the next step.
    void set_viscosity(float mu);           // [Pa s]
    void set_surface_tension(float sigma);  // [N/m]; Akinci's gamma under akinci2013
    // The surface tension's model (solver.surface_tension.model); the density method stays as
    // the scene chose it (CSF's continuity default is the scene's, not the switch's).
    void set_surface_tension_model(SurfaceTensionModel model);
    // Akinci's beta of the walls, and of each body that sets no adhesion of its own.
    void set_adhesion(float beta);
    void set_max_time_step(float dt);  // [s]
    // Pours `particles` more from the scene's first nozzle, or, when it has none, from
    // `nozzle` (by default pour_nozzle(scene()): above the tank's centre).
    void pour(long particles);
    void pour(long particles, const EmitterDef& nozzle);
    // Puts body `index` at `position`, at rest, its orientation kept.
    void drop_body(size_t index, glm::vec3 position);
    // Adds velocity_change, weighted by (1 - r/radius)^2, to the fluid within radius of centre.
    void push_fluid(glm::vec3 centre, float radius, glm::vec3 velocity_change);
    // Shakes the tank by `motion` from its start on (which must not lie in the past).
    void shake_tank(const TankMotionDef& motion);

    // The state that carries from step to step, as bytes: restore_state into a world built
    // from the same scene continues the run (bit for bit where no body touches anything).
    // Throws std::runtime_error on bytes of another scene.
    std::string save_state() const;
    void restore_state(const std::string& bytes);

    // The core's simulation behind this world, for Buoy's own layers (the writers, the
    // renderer); its interface is not part of the public API.
    Simulation& simulation();
    const Simulation& simulation() const;

  private:
    std::unique_ptr<Simulation> simulation_;
    WorldOptions options_;
};

}  // namespace buoy
