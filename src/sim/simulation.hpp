#pragma once
// The simulated world: fluid particles, static boundary particles and the neighbour grid,
// built from a WorldDef, advanced by step().
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/padded_vector.hpp"
#include "bodies/rigid_bodies.hpp"
#include "buoy/scene.hpp"
#include "sph/dfsph_stages.hpp"
#include "sph/emitter.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"
#include "sph/pair_visit_log.hpp"
#include "sph/simd/simd_mode.hpp"
#include "sph/surface_tension.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

class FluidExchange;

// Memory a Simulation holds per particle: for a fluid particle its state, the re-sort buffers (6
// floats and the id), the sort plan (key, order and a migrant slot) and, with surface tension,
// Müller's spare scratch float or CSF's normals; for a wall particle its position, psi, density,
// pressure and own share of density. Used by the memory check and reported by `buoy bench`.
constexpr size_t kBytesPerFluidParticle = FluidState::bytes_per_particle + 7 * 4 + 3 * 4;
constexpr size_t bytes_per_fluid_particle(const SolverDef& solver) {
    if (solver.surface_tension_model == SurfaceTensionModel::Akinci2013)
        return kBytesPerFluidParticle + SurfaceNormals::bytes_per_particle(false);
    if (solver.surface_tension <= 0.0f) return kBytesPerFluidParticle;
    return kBytesPerFluidParticle + (solver.surface_tension_model == SurfaceTensionModel::Csf
                                         ? SurfaceNormals::bytes_per_particle(true)
                                         : 4);
}
constexpr size_t kBytesPerWallParticle = 7 * 4;

// z-cells per support radius of the neighbour grid (grid.hpp): measured fastest for the
// SIMD sums on seed20k (docs/notes/2026-12-13-performance.md).
constexpr int kGridZSplit = 2;

// Wall-clock seconds spent in each stage of the step, summed over the run.
struct StageSeconds {
    double grid = 0.0;       // re-sort by cell
    double density = 0.0;    // fluid and wall density sums (WCSPH: and the equation of state)
    double pressure = 0.0;   // the two solvers (DFSPH); WCSPH: the fluid's equation of state
                             // again after impulse coupling's density share
    double forces = 0.0;     // accelerations
    double coupling = 0.0;   // rigid bodies: placing their particles, fluid forces, Bullet
    double integrate = 0.0;  // time step, integration, containment, emitters
};

struct RunStatistics {
    long steps = 0;
    long particles_lost = 0;    // left the domain (above an open top) and were removed
    long wall_corrections = 0;  // particle-steps put back inside by the safety net
    long density_evaluations = 0;
    double sum_mean_neighbours = 0.0;
    double sum_mean_density_error = 0.0;
    double max_density_error = 0.0;
    double dt_min = std::numeric_limits<double>::infinity();
    double dt_max = 0.0;
    DensityStats last_density;
    StageSeconds stage_seconds;
    // DFSPH: iterations of the two solvers, summed, and their last results.
    long density_iterations = 0;
    long divergence_iterations = 0;
    SolveStats last_density_solve;
    SolveStats last_divergence_solve;
    double max_solver_density_error = 0.0;  // largest mean error a density solve ended with
    // The fluid's impulse on the container (walls and obstacles) since the start [N s], from
    // the fluid's momentum balance over each step (output.loads; Simulation::step).
    glm::dvec3 container_impulse{0.0};
};

// How one world runs, whatever else the process runs: each world keeps its own.
struct ExecutionOptions {
    int threads = 0;  // OpenMP threads of its parallel regions; 0: the caller's
    SimdChoice simd = SimdChoice::best();  // how its neighbour sums run
    // Bytes the world may hold; a scene that needs more is refused (SceneError). Unset: the
    // machine's physical memory. The command passes the memory available when it starts
    // (available_memory_bytes).
    std::optional<double> memory_budget_bytes;
    // A split world's part `part` of `parts` (sim/fluid_exchange.hpp): it makes only the
    // fluid of the cells whose key mod `parts` is `part` (each particle on one part, with the
    // id it has in the whole world), and its first exchange sends them where they belong.
    // 1 part: the whole world.
    int part = 0, parts = 1;
};

class Simulation {
  public:
    // Throws SceneError when the scene cannot be built (too many particles for the memory
    // budget).
    explicit Simulation(const WorldDef& def, const ExecutionOptions& options = {});

    // One time step, no longer than dt_limit. Throws SimulationError.
    void step(double dt_limit = std::numeric_limits<double>::infinity());
    // Re-sorts and recomputes density and pressure for the current positions, so that
    // output and probes see a consistent state. The next step reuses the work.
    void refresh();
    // Called at the start of every step, once density and pressure are fresh for the
    // positions at time(): what it reads (probe_values, the fluid) costs no refresh. For
    // probes taken every step (output.probe_fps); none: nothing is called.
    void set_step_start_observer(std::function<void()> observer) {
        step_start_observer_ = std::move(observer);
    }
    // Values of the scene's probes at the current time (calls refresh()).
    std::vector<double> probe_values();
    // Height of the free surface above (x, z) at the current time, read as `mode` says (calls
    // refresh()).
    double surface_height_at(float x, float z, HeightMode mode);

    double time() const { return time_; }
    float last_time_step() const { return last_dt_; }
    const FluidState& fluid() const { return fluid_; }
    // The walls this world holds: a split world's part holds those near its region
    // (keep_walls_near_region).
    const BoundaryParticles& boundary() const { return boundary_; }
    // The scene's boundary particles, all of them.
    size_t walls_in_scene() const { return walls_in_scene_; }
    // Bytes this world holds for its particles, walls and grid (src/sim/bytes_held.cpp).
    double bytes_held() const;
    const RigidBodies& bodies() const { return *bodies_; }
    const FluidParams& params() const { return params_; }
    const WorldDef& def() const { return def_; }
    const ExecutionOptions& options() const { return options_; }
    // The whole grid; its cells' keys are the same on every part of a split world.
    const GridGeometry& grid() const { return grid_; }
    // The grid of fluid_cells() and boundary_cells(): the whole grid, or the window of it that
    // a split world's part holds.
    const GridGeometry& cells_grid() const { return cells_grid_; }
    const CellRanges& fluid_cells() const { return fluid_cells_; }
    const PairVisitLog& visit_log() const { return visit_log_; }
    const CellRanges& boundary_cells() const { return boundary_cells_; }
    const RunStatistics& stats() const { return stats_; }
    const DfsphState& dfsph() const { return dfsph_; }
    size_t initial_particles() const { return initial_particles_; }
    long emitted_particles() const;
    // The particle sets the neighbour sums run over, as of the last refresh().
    NeighbourSets neighbour_sets() const;
    const ParticleFloats& wall_share() const { return wall_share_; }
    // Morris & Monaghan's alpha of each fluid particle, in the fluid's order (after a refresh);
    // empty without the switch (solver.artificial_viscosity's model "morris_monaghan1997").
    const ParticleFloats& switch_alpha() const { return switch_alpha_; }
    // The continuity density of each fluid particle, likewise; empty with summation density.
    const ParticleFloats& carried_density() const { return carried_density_; }
    // The per-particle arrays this world carries from step to step beside the fluid's, in a
    // fixed order: the continuity density, the switch's alphas, DFSPH's warm starts
    // (kappa_density, kappa_divergence) and pressures (applied), those the scene uses.
    std::vector<const ParticleFloats*> carried_arrays() const;

    // Everything that carries from one step to the next (io/checkpoint.hpp): the fluid's
    // positions, velocities and identities in their order, the solvers' warm starts, the
    // nozzles' progress, the bodies' motion, the clock and the statistics. Call save_state
    // after refresh() (as a written frame does); restore_state into a world built from the
    // same scene continues the run: bit for bit where no body touches anything (Bullet's
    // contact caches are not saved). Throws std::runtime_error on bytes of another scene.
    std::string save_state() const;
    // With `own_part`, a split world's part restores its own particles only (its piece of a
    // checkpoint, sorted by cell): the first exchange then sends them where they belong
    // (FluidExchange::begin_from_parts).
    void restore_state(const std::string& bytes, bool own_part = false);
    // The same for a world split over processes (set_exchange), from rank 0: the whole fluid,
    // gathered in the order one process holds it, and the statistics summed over the
    // processes, with this world's clock, bodies and ids. Any number of processes, or one,
    // can restore it: each keeps its own share at its first exchange (restore before it).
    // The carried arrays (carried_arrays(), in its order) gathered likewise.
    std::string save_state(const FluidState& whole_fluid,
                           const std::vector<ParticleFloats>& whole_carried,
                           const RunStatistics& stats) const;
    // A saved state (save_state) with its fluid and carried arrays replaced by these, the
    // rest as saved: a checkpoint written in pieces, its particles gathered again. Throws
    // std::runtime_error on bytes that are not a state.
    std::string state_with_fluid(const std::string& state, const FluidState& whole_fluid,
                                 const std::vector<ParticleFloats>& whole_carried) const;

    // On: the re-sort copies the sorted particles back into the fluid's arrays instead of
    // swapping them with scratch buffers, so that views of the arrays taken before a step see
    // the state after it (the copy costs a pass over 28 bytes a particle). New particles can
    // still move the arrays, when more come than they have room for (fluid().x.capacity()).
    // Turning it on makes room for every particle the scene can have (its blocks, its nozzles'
    // budgets and what pour() added), which may move the arrays once, now.
    void set_arrays_in_place(bool on);
    bool arrays_in_place() const { return arrays_in_place_; }

    // Runs this world as one part of a world split over processes (sim/fluid_exchange.hpp):
    // from the next re-sort on, fluid() holds the particles this part owns and, between a
    // re-sort and the step's force pass, the ghosts of its neighbours too (is_ghost). Set it
    // before the first step or refresh, on every part alike. WCSPH, and bodies under pressure
    // coupling, for now: throws SceneError naming the scene key of anything else that cannot
    // run split yet (DFSPH, impulse coupling, CSF's and Akinci's surface tension). Of the live
    // changes, pour() does not split yet (its new particles would come on every part).
    void set_exchange(FluidExchange* exchange);
    // Whether fluid() particle i is a ghost (always false without an exchange).
    bool is_ghost(size_t i) const { return i < ghost_.size() && ghost_[i] != 0; }
    // The particles this part owns (all of them without an exchange).
    size_t owned_particles() const;

    // Live changes (the viewer's controls), in effect from the next step.
    void set_viscosity(float mu) { params_.viscosity = mu; }
    void set_surface_tension(float sigma) { params_.surface_tension = sigma; }
    // The force's model: its coefficient (set_surface_tension) is then sigma, or gamma for
    // Akinci's. The density method stays as the scene chose it.
    void set_surface_tension_model(SurfaceTensionModel model) { params_.tension_model = model; }
    // Akinci's beta of the walls, and of each body that sets none of its own.
    void set_adhesion(float beta);
    void set_max_time_step(float dt) { def_.solver.time_step_max = dt; }
    // Pours `particles` more, starting now, from the scene's first emitter (which then also
    // pours its own budget from now on), or from `nozzle` when the scene has none. One
    // stream: a second nozzle in the same place would put particles on top of the first's.
    void pour(const EmitterDef& nozzle, long particles);
    // Puts a body at `position`, at rest, with its orientation kept.
    void drop_body(size_t body, glm::vec3 position);
    // Adds `velocity_change`, weighted by (1 - r/radius)^2, to the fluid within `radius` of
    // `centre` (the viewer's grab tool).
    void push_fluid(glm::vec3 centre, float radius, glm::vec3 velocity_change);
    // Shakes the tank by `motion` from its start on, in place of the scene's (the viewer's
    // shake). The motion must start at or after the present time from where the tank is.
    void shake_tank(const TankMotionDef& motion);

  private:
    void sort_fluid();
    // With an exchange: the ghosts leave the fluid's arrays once the forces are summed, and the
    // owned particles' cells are kept for the next exchange.
    void drop_ghosts();
    // The step's motion over all parts (the largest speed and acceleration, finiteness).
    MotionStats over_all_parts(MotionStats motion) const;
    void step_wcsph(double dt_limit);
    void step_dfsph(double dt_limit);
    void finish_step(float dt);
    void keep_own_new_particles(size_t first_new);
    void move_particles(size_t from, size_t from_end, size_t to);
    // The fluid's load on the container (output.loads): its momentum after the step's
    // re-sort, then the balance once it has moved (before the nozzles add to it).
    void start_load_balance();
    void add_container_impulse(float dt);
    glm::dvec3 fluid_momentum() const;
    void set_dfsph_pressures();
    void throw_if_diverged(const MotionStats& motion) const;
    void update_density_and_pressure();
    void mark_stale();
    DensityStats add_body_density_share(const DensityStats& fluid_and_walls);
    DensityStats use_carried_density(const ContinuityRate& continuity);
    void advance_switch_alpha(const ContinuityRate& rate);
    // CSF's or Akinci's surface tension added to the accelerations (sph/surface_tension.hpp);
    // false where there is none to add.
    bool add_surface_tension(const NeighbourSets& sets);

    WorldDef def_;
    ExecutionOptions options_;
    FluidParams params_;
    GridGeometry grid_;
    FluidState fluid_;
    // Gather targets of the re-sort, swapped with fluid_'s arrays: only what is carried from
    // step to step (the rest is recomputed after the sort). Between two sorts their float
    // arrays are idle, and neighbour_sets() lends them to the SIMD sums as scratch: mutable.
    mutable struct ResortBuffers {
        ParticleFloats x, y, z, vx, vy, vz;
        std::vector<uint32_t> id;
        ParticleFloats kappa_density, kappa_divergence, applied;  // DFSPH only
        ParticleFloats spare;    // with surface tension: the force sums' 7th array
        ParticleFloats density;  // continuity density and the viscosity switch only
        // Continuity density and the viscosity switch: the density rate, from the density pass
        // (lent through neighbour_sets()).
        ParticleFloats density_rate;
    } scratch_;
    // The continuity density (solver.density "continuity"), in the fluid's order: the state
    // that fluid_.density is set to after each refresh (which sums the walls' and bodies'
    // densities, and the fluid's in passing). Empty with summation density.
    ParticleFloats carried_density_;
    float density_step_ = 0.0f;  // the step it is still to be advanced over, at the next refresh
    // Morris & Monaghan's alpha of each particle (solver.artificial_viscosity's switch), in the
    // fluid's order, and the step it is still to be advanced over. Empty without the switch.
    ParticleFloats switch_alpha_;
    float switch_step_ = 0.0f;
    DfsphState dfsph_;              // DFSPH only
    DfsphSplit dfsph_split_;        // DFSPH split over processes (set_exchange)
    SurfaceNormals normals_;        // CSF's and Akinci's surface tension only
    ParticleFloats body_adhesion_;  // Akinci's beta per body (akinci2013 only)
    BoundaryParticles boundary_;
    ParticleFloats wall_share_;  // the walls' own share of their density (constant)
    size_t walls_in_scene_ = 0;
    void build_walls();
    bool dfsph_pressure_walls() const;
    void walls_warm_start_from_whole();
    void fit_to_region();
    void check_none_left_window() const;
    // The grid of the cell ranges: grid_, or a split part's window of it (fit_to_region).
    GridGeometry cells_grid_;
    bool windowed() const { return cells_grid_.cell_count() != grid_.cell_count(); }
    long walls_version_ = 0;      // the exchange's regions_version() the walls were kept for
    bool walls_trimmed_ = false;  // boundary_ holds the walls near this part's region only
    // Trimmed, with DFSPH's pressure walls: each wall's index in the whole set, and the whole
    // set's warm starts as their owners last found them (what a checkpoint saves).
    std::vector<uint32_t> wall_whole_index_;
    ParticleFloats whole_walls_kappa_density_;
    CellRanges fluid_cells_, boundary_cells_;
    SortPlan plan_;
    std::vector<Emitter> emitters_;
    std::unique_ptr<RigidBodies> bodies_;
    RunStatistics stats_;
    size_t initial_particles_ = 0;
    double time_ = 0.0;
    float last_dt_ = 0.0f;
    bool fresh_ = false;
    std::function<void()> step_start_observer_;
    bool arrays_in_place_ = false;
    size_t particle_capacity_ = 0;  // the blocks' lattice points and the nozzles' budgets
    // The density pass's record of the fluid pairs' walk, for the force pass (it is scratch
    // that the const neighbour_sets() lends out, as scratch_ is).
    mutable PairVisitLog visit_log_;
    glm::dvec3 momentum_at_step_start_{0.0};
    FluidExchange* exchange_ = nullptr;
    std::vector<uint8_t> ghost_, ghost_scratch_;  // with an exchange: 1 per ghost
    // With an exchange: CellRanges::first_index of the fluid after a re-sort (collective).
    uint32_t first_index_over_parts();
    std::vector<double> first_keys_, all_first_keys_;
    std::vector<ParticleFloats*> carried_arrays();
    std::string save_state(const FluidState& fluid, const ParticleFloats& carried_density,
                           const ParticleFloats& switch_alpha, const ParticleFloats& kappa_density,
                           const ParticleFloats& kappa_divergence, const ParticleFloats& applied,
                           const RunStatistics& stats) const;
    // The five places of carried arrays in the state (carried density, alphas, kappas,
    // applied), filled from whole_carried (carried_arrays()'s order), `none` elsewhere.
    void place_carried(const std::vector<ParticleFloats>& whole_carried, const ParticleFloats& none,
                       const ParticleFloats* places[5]) const;
    std::vector<ParticleFloats*> carried_arrays_;  // what the exchange carries
    // Impulse coupling split over processes (sim/split_contact_sums.cpp): the contacts' sums as
    // one process's deterministic_sum gives them; the first id a nozzle gave this step.
    void split_contact_sums(const ImpulseScratch& scratch, glm::dvec3& j_sum,
                            glm::dvec3& l_sum) const;
    uint32_t first_new_id_ = 0;
    std::vector<uint32_t> last_cells_;  // the owned particles' cells at the last sort
    // Made as a part (ExecutionOptions::parts): the first re-sort sorts its own particles and
    // starts the exchange from them (start_from_own_part).
    bool pending_part_start_ = false;
    void start_from_own_part();
    void reorder_fluid(const std::vector<uint32_t>& order);
    bool ghosts_held_ = false;  // since the last exchange
};

// Mass that makes a particle on a cubic lattice of the given spacing have the rest density
// under the density kernel of `pair` (the lattice sum of Poly6 is about 1 % above 1 / s^3 at
// h = 2 s).
float lattice_particle_mass(float spacing, float rest_density, const KernelConstants& kernel,
                            KernelPair pair);

}  // namespace buoy
