#include "bodies/rigid_bodies.hpp"

#include <algorithm>
#include <cmath>

#include "bodies/pressure_coupling.hpp"
#include "sph/cell_keys.hpp"
#include "sph/surface_tension.hpp"

namespace buoy {

RigidBodies::RigidBodies(const WorldDef& def, const FluidParams& params, int layers)
    : defs_(def.bodies), coupling_(def.coupling), rigid_(def) {
    for (size_t k = 0; k < defs_.size(); ++k) {
        const BodyDef& b = defs_[k];
        if (coupling_.method == CouplingMethod::Impulse)
            density_shares_.emplace_back(b, params.spacing, layers, params.mass, params.kernel.h);
        if (coupling_.method != CouplingMethod::Pressure) continue;
        const BodySamples s = sample_body(b, params.spacing, layers, params.mass);
        local_.insert(local_.end(), s.local.begin(), s.local.end());
        local_psi_.insert(local_psi_.end(), s.psi.begin(), s.psi.end());
        owner_.insert(owner_.end(), s.local.size(), uint32_t(k));
    }
    force_.assign(defs_.size(), glm::dvec3(0.0));
    torque_.assign(defs_.size(), glm::dvec3(0.0));
    const size_t n = local_.size();
    for (auto* a : {&wx_, &wy_, &wz_, &sorted_.vx, &sorted_.vy, &sorted_.vz, &fx_, &fy_, &fz_})
        a->reserve(n);
}

void RigidBodies::place_particles(const GridGeometry& grid, const SimdChoice& simd,
                                  const GridGeometry* window) {
    const size_t n = local_.size();
    wx_.resize(n), wy_.resize(n), wz_.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const BodyState& s = rigid_.state(owner_[i]);
        const glm::vec3 p = s.position + s.orientation * local_[i];
        wx_[i] = p.x, wy_[i] = p.y, wz_[i] = p.z;
    }
    // Particles outside the domain (a body above an open top's headroom) are left out.
    if (window)
        order_small_set(grid, wx_, wy_, wz_, plan_, simd);
    else
        plan_cell_sort(grid, wx_, wy_, wz_, plan_, cells_, simd);
    const auto& order = plan_.new_to_old;
    if (window) {
        sorted_keys_.resize(order.size());
        for (size_t i = 0; i < order.size(); ++i) sorted_keys_[i] = plan_.keys[order[i]];
        plan_sorted_window_ranges(grid, *window, sorted_keys_, cells_);
    }
    BoundaryParticles& q = sorted_.particles;
    gather(order, gather_pair(wx_, q.x), gather_pair(wy_, q.y), gather_pair(wz_, q.z),
           gather_pair(local_psi_, q.psi), gather_pair(owner_, sorted_.body));
    const size_t m = order.size();
    q.density.resize(m), q.pressure.resize(m);
    sorted_.vx.resize(m), sorted_.vy.resize(m), sorted_.vz.resize(m);
    for (size_t i = 0; i < m; ++i) {
        const BodyState& s = rigid_.state(sorted_.body[i]);
        const glm::vec3 v = s.velocity_at(glm::vec3(q.x[i], q.y[i], q.z[i]));
        sorted_.vx[i] = v.x, sorted_.vy[i] = v.y, sorted_.vz[i] = v.z;
    }
}

BodyParticleForces* RigidBodies::particle_forces_to_fill() {
    if (coupling_.method != CouplingMethod::Pressure) return nullptr;
    const size_t n = sorted_.size();
    fx_.resize(n), fy_.resize(n), fz_.resize(n);
    particle_forces_ = {fx_.data(), fy_.data(), fz_.data(), false};
    return &particle_forces_;
}

void RigidBodies::sum_fluid_forces(const NeighbourSets& sets, const FluidParams& params,
                                   const FluidState& fluid, std::span<const float> adhesion) {
    if (coupling_.method != CouplingMethod::Pressure) return;
    if (!particle_forces_.filled || fx_.size() != sorted_.size())
        body_particle_forces(sets, params, fluid, fx_, fy_, fz_);
    particle_forces_.filled = false;  // used once
    if (params.akinci_tension() && adhesion.size() == defs_.size())
        add_akinci_adhesion_onto_bodies(sets, params, adhesion, fluid, fx_.data(), fy_.data(),
                                        fz_.data());
    if (reduce_particle_forces_) reduce_particle_forces_(sorted_.particles, fx_, fy_, fz_);
    // Per body, in the particles' sorted order (fixed by their positions, not by threads).
    std::fill(force_.begin(), force_.end(), glm::dvec3(0.0));
    std::fill(torque_.begin(), torque_.end(), glm::dvec3(0.0));
    const BoundaryParticles& q = sorted_.particles;
    for (size_t i = 0; i < sorted_.size(); ++i) {
        const uint32_t k = sorted_.body[i];
        const glm::dvec3 f(fx_[i], fy_[i], fz_[i]);
        const glm::dvec3 r =
            glm::dvec3(q.x[i], q.y[i], q.z[i]) - glm::dvec3(rigid_.state(k).position);
        force_[k] += f;
        torque_[k] += glm::cross(r, f);
    }
}

void RigidBodies::add_density_share(const FluidParams& params, FluidState& fluid) const {
    for (size_t k = 0; k < density_shares_.size(); ++k)
        density_shares_[k].add_to(rigid_.state(k), params, fluid);
}

float RigidBodies::max_surface_speed() const {
    float v = 0.0f;
    for (size_t k = 0; k < defs_.size(); ++k) {
        const BodyState& s = rigid_.state(k);
        v = std::max(v, std::sqrt(glm::dot(s.velocity, s.velocity)) +
                            defs_[k].bounding_radius() *
                                std::sqrt(glm::dot(s.angular_velocity, s.angular_velocity)));
    }
    return v;
}

void RigidBodies::advance(double time, float dt, FluidState& fluid, float spacing) {
    if (coupling_.method == CouplingMethod::Pressure)
        for (size_t k = 0; k < defs_.size(); ++k) rigid_.add_force(k, force_[k], torque_[k]);
    if (coupling_.method == CouplingMethod::Impulse) resolve_contacts(time, dt, fluid, spacing);
    rigid_.step(time, dt);
}

// The fluid has moved; the bodies have not yet. The contacts' impulses enter the body's
// velocity before its step, so that Bullet's step sees them together with gravity and the
// body's own contacts (the floor): a body at rest on the water or on the floor then ends the
// step at rest. Applied after the step, the body would end every step with the step's impulse
// in its velocity, g dt from rest for a floating body (0.035 m/s at DFSPH's 3.6 ms steps).
void RigidBodies::resolve_contacts(double time, float dt, FluidState& fluid, float spacing) {
    // A particle's radius: half a spacing.
    const float contact = 0.5f * spacing;
    for (size_t k = 0; k < defs_.size(); ++k) {
        const bool moves = rigid_.moves(k, time);
        const float inverse_mass = moves ? 1.0f / rigid_.mass(k) : 0.0f;
        glm::dvec3 linear, angular;
        resolve_particle_contacts(defs_[k], rigid_.state(k), inverse_mass,
                                  rigid_.inverse_inertia(k, time), contact, coupling_.restitution,
                                  fluid, impulse_scratch_, linear, angular,
                                  contact_sums_ ? &contact_sums_ : nullptr);
        rigid_.add_impulse(k, linear, angular, time);
        force_[k] = linear / double(dt);
        torque_[k] = angular / double(dt);
    }
}

}  // namespace buoy

namespace buoy {

void RigidBodies::teleport(size_t body, glm::vec3 position, double time) {
    rigid_.teleport(body, position, time);
}

}  // namespace buoy
