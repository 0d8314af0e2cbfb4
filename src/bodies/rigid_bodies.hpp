#pragma once
#include <functional>
// The rigid bodies of a world and their coupling to the fluid: Bullet for the bodies'
// motion, boundary particles on their surfaces (pressure coupling) or particle impulses
// (impulse coupling), and the per-body force, torque and impulse of each step.
#include <memory>
#include <span>
#include <vector>

#include "base/padded_vector.hpp"
#include "bodies/body_density_share.hpp"
#include "bodies/body_sampling.hpp"
#include "bodies/impulse_coupling.hpp"
#include "bodies/rigid_world.hpp"
#include "buoy/scene.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

class RigidBodies {
  public:
    // `layers` and `lattice_mass` as for the walls (box_sampling.hpp).
    RigidBodies(const WorldDef& def, const FluidParams& params, int layers);

    size_t size() const { return defs_.size(); }
    bool empty() const { return defs_.empty(); }
    const BodyDef& def(size_t body) const { return defs_[body]; }
    const BodyState& state(size_t body) const { return rigid_.state(body); }
    float mass(size_t body) const { return defs_[body].density * defs_[body].volume(); }
    // Force and torque the fluid exerted in the last step (pressure coupling), or the
    // impulses of the last step divided by its length (impulse coupling).
    glm::dvec3 fluid_force(size_t body) const { return force_[body]; }
    glm::dvec3 fluid_torque(size_t body) const { return torque_[body]; }
    CouplingMethod method() const { return coupling_.method; }

    // Boundary particles, sorted into `grid` by place_particles (empty for impulse coupling).
    const BodyBoundary& particles() const { return sorted_; }
    const CellRanges& cells() const { return cells_; }
    // The same particles, for the density and pressure stages to fill in.
    BoundaryParticles& particles_to_update() { return sorted_.particles; }
    size_t sampled_particles() const { return local_.size(); }
    // Moves the particles to the bodies' current poses and sorts them into the grid. With a
    // `window` of the grid (a split world's part, Simulation::fit_to_region), cells() are drawn
    // over the window (plan_sorted_window_ranges), the particles still sorted on the grid, so
    // that every part holds them alike.
    void place_particles(const GridGeometry& grid, const SimdChoice& simd,
                         const GridGeometry* window = nullptr);

    // Pressure coupling: arrays for the force stage to fill in with the fluid's force on each
    // body particle (compute_accelerations), or null under other couplings.
    BodyParticleForces* particle_forces_to_fill();
    // Pressure coupling: the fluid's force and torque on each body for the current state,
    // from the particle forces the force stage filled in since particle_forces_to_fill, or
    // else summed here (body_particle_forces), with the reaction of Akinci's adhesion where
    // the surface tension model is akinci2013 (beta per body in `adhesion`).
    void sum_fluid_forces(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, std::span<const float> adhesion = {});
    // A world split over processes (sim/fluid_exchange.hpp): called with the fluid's force on
    // each body particle before they are summed per body, to make it the whole fluid's (each
    // process keeps the forces on the particles in its own cells and the processes add them
    // up), so that every process moves the bodies alike.
    using ParticleForceReduction =
        std::function<void(const BoundaryParticles& particles, ParticleFloats& fx,
                           ParticleFloats& fy, ParticleFloats& fz)>;
    void set_particle_force_reduction(ParticleForceReduction reduce) {
        reduce_particle_forces_ = std::move(reduce);
    }
    // Impulse coupling, split over processes: the contacts' sums over the whole fluid.
    void set_contact_sums(ContactSums sums) { contact_sums_ = std::move(sums); }
    // Impulse coupling: whether the bodies add their share to the fluid's density, and adding
    // it (call after the density sum, before the pressures; body_density_share.hpp).
    bool shares_density() const { return !density_shares_.empty(); }
    void add_density_share(const FluidParams& params, FluidState& fluid) const;
    // Largest speed of any body surface point (for the time step).
    float max_surface_speed() const;
    // Advances the bodies by dt from `time` (gravity, fluid forces, contacts); with impulse
    // coupling the moved fluid particles' contacts with the bodies are resolved first.
    void advance(double time, float dt, FluidState& fluid, float spacing);
    // The gravity the bodies feel from the next step on (a shaken tank's frame changes it).
    void set_gravity(glm::vec3 gravity) { rigid_.set_gravity(gravity); }
    // Moves a body to `position`, at rest (the viewer's "drop the ball").
    void teleport(size_t body, glm::vec3 position, double time);
    // The bodies' motion (RigidWorld::save); the rest is rebuilt from it each step.
    void save(StateWriter& out) const { rigid_.save(out); }
    void restore(StateReader& in) { rigid_.restore(in); }

  private:
    void resolve_contacts(double time, float dt, FluidState& fluid, float spacing);

    std::vector<BodyDef> defs_;
    CouplingDef coupling_;
    RigidWorld rigid_;
    // Samples in body order: body-frame offset, psi and owner.
    std::vector<glm::vec3> local_;
    ParticleFloats local_psi_;
    std::vector<uint32_t> owner_;
    // World positions and velocities in body order (the sort's input), then sorted by cell.
    ParticleFloats wx_, wy_, wz_;
    BodyBoundary sorted_;
    CellRanges cells_;
    SortPlan plan_;
    std::vector<uint32_t> sorted_keys_;   // with a window: the grid's key of each sorted particle
    ParticleFloats fx_, fy_, fz_;         // fluid force on each sorted particle
    BodyParticleForces particle_forces_;  // fx_, fy_, fz_ lent to the force stage
    std::vector<glm::dvec3> force_, torque_;
    ImpulseScratch impulse_scratch_;
    std::vector<BodyDensityShare> density_shares_;  // impulse coupling, one per body
    ParticleForceReduction reduce_particle_forces_;
    ContactSums contact_sums_;
};

}  // namespace buoy
