#include "bodies/impulse_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "sph/reduce.hpp"

namespace buoy {

float signed_distance(const BodyDef& shape, const BodyState& state, glm::vec3 p,
                      glm::vec3& normal) {
    const glm::vec3 d = p - state.position;
    if (shape.shape == BodyShape::Sphere) {
        const float len = std::sqrt(glm::dot(d, d));
        normal = len > 0.0f ? d / len : glm::vec3(0.0f, 1.0f, 0.0f);
        return len - shape.radius;
    }
    const glm::vec3 local = glm::inverse(state.orientation) * d;
    if (shape.shape == BodyShape::Mesh) {
        glm::vec3 n_local;
        const float dist = shape.mesh->signed_distance(local, n_local);
        normal = state.orientation * n_local;
        return dist;
    }
    const glm::vec3 half = 0.5f * shape.size;
    const glm::vec3 q = glm::abs(local) - half;
    glm::vec3 n_local(0.0f);
    float dist;
    if (q.x > 0.0f || q.y > 0.0f || q.z > 0.0f) {
        const glm::vec3 outside = glm::max(q, glm::vec3(0.0f));
        dist = std::sqrt(glm::dot(outside, outside));
        for (int a = 0; a < 3; ++a) n_local[a] = local[a] < 0.0f ? -outside[a] : outside[a];
        n_local /= dist;
    } else {
        // Inside: out through the nearest face.
        int a = 0;
        if (q.y > q[a]) a = 1;
        if (q.z > q[a]) a = 2;
        dist = q[a];
        n_local[a] = local[a] < 0.0f ? -1.0f : 1.0f;
    }
    normal = state.orientation * n_local;
    return dist;
}

void resolve_particle_contacts(const BodyDef& shape, const BodyState& state, float inverse_mass,
                               const glm::mat3& inverse_inertia, float contact_distance,
                               float restitution, FluidState& fluid, ImpulseScratch& scratch,
                               glm::dvec3& linear, glm::dvec3& angular,
                               const ContactSums* split_sums) {
    const size_t n = fluid.size();
    for (auto* a : {&scratch.jx, &scratch.jy, &scratch.jz, &scratch.lx, &scratch.ly, &scratch.lz})
        a->assign(n, 0.0f);
    const float inv_m = 1.0f / fluid.mass;
    // Bodies are small next to the fluid: test the particles near the body's bounding sphere.
    const float reach = shape.bounding_radius() + contact_distance;
    const long ln = long(n);
#pragma omp parallel for schedule(static)
    for (long il = 0; il < ln; ++il) {
        const size_t i = size_t(il);
        const glm::vec3 p(fluid.x[i], fluid.y[i], fluid.z[i]);
        const glm::vec3 r = p - state.position;  // contact point from the centre of mass
        if (glm::dot(r, r) > reach * reach) continue;
        glm::vec3 normal;
        const float dist = signed_distance(shape, state, p, normal);
        if (dist >= contact_distance) continue;
        const glm::vec3 v(fluid.vx[i], fluid.vy[i], fluid.vz[i]);
        const float vn = glm::dot(v - state.velocity_at(p), normal);
        if (vn < 0.0f) {
            // Two-body collision along the normal: j = -(1 + e) v_n / K, with
            // K = 1/m + 1/M + n . ((I^-1 (r x n)) x r).
            const glm::vec3 rn = glm::cross(r, normal);
            const float k =
                inv_m + inverse_mass + glm::dot(normal, glm::cross(inverse_inertia * rn, r));
            const glm::vec3 j = (-(1.0f + restitution) * vn / k) * normal;
            fluid.vx[i] += j.x * inv_m, fluid.vy[i] += j.y * inv_m, fluid.vz[i] += j.z * inv_m;
            const glm::vec3 l = glm::cross(r, -j);
            scratch.jx[i] = j.x, scratch.jy[i] = j.y, scratch.jz[i] = j.z;
            scratch.lx[i] = l.x, scratch.ly[i] = l.y, scratch.lz[i] = l.z;
        }
        const glm::vec3 moved = p + (contact_distance - dist) * normal;
        fluid.x[i] = moved.x, fluid.y[i] = moved.y, fluid.z[i] = moved.z;
    }
    if (split_sums) {
        glm::dvec3 j_sum, l_sum;
        (*split_sums)(scratch, j_sum, l_sum);
        linear = -j_sum;
        angular = l_sum;
        return;
    }
    linear = -glm::dvec3(deterministic_sum(n, [&](size_t i) { return double(scratch.jx[i]); }),
                         deterministic_sum(n, [&](size_t i) { return double(scratch.jy[i]); }),
                         deterministic_sum(n, [&](size_t i) { return double(scratch.jz[i]); }));
    angular = glm::dvec3(deterministic_sum(n, [&](size_t i) { return double(scratch.lx[i]); }),
                         deterministic_sum(n, [&](size_t i) { return double(scratch.ly[i]); }),
                         deterministic_sum(n, [&](size_t i) { return double(scratch.lz[i]); }));
}

}  // namespace buoy
