#pragma once
// Impulse coupling (the design's method): a fluid particle closer to a body than its radius
// has the normal component of its velocity relative to the body's surface reflected (with a
// restitution), its tangential component kept; the body takes the opposite impulse at the
// contact point, so linear and angular momentum are conserved. The particle is then moved
// out to the contact distance (a position change, no momentum). The fluid's density next to
// the body counts the body's share (body_density_share.hpp), but only these impulses push.
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "base/padded_vector.hpp"
#include "bodies/rigid_world.hpp"
#include "buoy/scene.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

// Signed distance from p to the body's surface (negative inside) and the outward normal.
float signed_distance(const BodyDef& shape, const BodyState& state, glm::vec3 p, glm::vec3& normal);

struct ImpulseScratch {
    ParticleFloats jx, jy, jz;  // impulse given to each fluid particle
    ParticleFloats lx, ly, lz;  // its angular impulse on the body, r x (-j)
};

// A world split over processes (sim/fluid_exchange.hpp): the sums of the scratch's j and l
// over the whole fluid, the same on every process and as one process sums them.
using ContactSums =
    std::function<void(const ImpulseScratch& scratch, glm::dvec3& j_sum, glm::dvec3& l_sum)>;

// Resolves the contacts of every fluid particle with one body; returns the linear and angular
// impulse the body receives (summed in a fixed order, or by `split_sums`). `inverse_mass` and
// `inverse_inertia` are zero for a body that does not move.
void resolve_particle_contacts(const BodyDef& shape, const BodyState& state, float inverse_mass,
                               const glm::mat3& inverse_inertia, float contact_distance,
                               float restitution, FluidState& fluid, ImpulseScratch& scratch,
                               glm::dvec3& linear, glm::dvec3& angular,
                               const ContactSums* split_sums = nullptr);

}  // namespace buoy
