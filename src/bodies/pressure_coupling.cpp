#include "bodies/pressure_coupling.hpp"

#include <cmath>

#include "sph/boundary_terms.hpp"
#include "sph/kernel_pairs.hpp"

namespace buoy {
namespace {

template <class Kernels>
void sum_forces(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                float* fx, float* fy, float* fz) {
    const KernelConstants& k = params.kernel;
    const BodyBoundary& body = *sets.bodies;
    const long n = long(body.size());
    const float m = fluid.mass;
    const float mu = params.viscosity;
    const float rho0 = params.rest_density;
    const float r2_min = 1e-12f * k.h2;  // as in compute_accelerations
    const bool no_slip = sets.body_no_slip;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* vx = fluid.vx.data();
    const float* vy = fluid.vy.data();
    const float* vz = fluid.vz.data();
    const float* rho = fluid.density.data();
    const float* p = fluid.pressure.data();
    const BoundaryParticles& q = body.particles;

#pragma omp parallel for schedule(static)
    for (long bl = 0; bl < n; ++bl) {
        const size_t b = size_t(bl);
        const float pb_over_rho2 = q.pressure[b] / (q.density[b] * q.density[b]);
        const float psi = q.psi[b];
        const float ubx = body.vx[b], uby = body.vy[b], ubz = body.vz[b];
        float sx = 0.0f, sy = 0.0f, sz = 0.0f;
        // (dx, dy, dz) = x_b - x_i, the negative of the fluid loop's x_i - x_b.
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, q.x[b], q.y[b], q.z[b], k.h2,
                           [&](uint32_t i, float dx, float dy, float dz, float r2) {
                               if (r2 < r2_min) return;
                               const float r = std::sqrt(r2);
                               const float rhoi = rho[i];
                               const float fp = boundary_pressure_factor<Kernels>(
                                   k, r, psi, p[i] / (rhoi * rhoi), pb_over_rho2);
                               // The fluid particle gets m fp (x_i - x_b); the body the opposite.
                               sx += m * fp * dx, sy += m * fp * dy, sz += m * fp * dz;
                               if (no_slip) {
                                   const float fv =
                                       boundary_viscous_factor(k, r, psi, mu, rhoi, rho0);
                                   sx += m * fv * (vx[i] - ubx), sy += m * fv * (vy[i] - uby),
                                       sz += m * fv * (vz[i] - ubz);
                               }
                           });
        fx[b] = sx, fy[b] = sy, fz[b] = sz;
    }
}

}  // namespace

void body_particle_forces(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, ParticleFloats& fx, ParticleFloats& fy,
                          ParticleFloats& fz) {
    const size_t n = sets.bodies ? sets.bodies->size() : 0;
    fx.resize(n), fy.resize(n), fz.resize(n);
    if (n == 0) return;
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        sum_forces<decltype(kernels)>(sets, params, fluid, fx.data(), fy.data(), fz.data());
    });
}

}  // namespace buoy
