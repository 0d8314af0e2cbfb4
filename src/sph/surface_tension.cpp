#include "sph/surface_tension.hpp"

#include <cmath>

#include "sph/kernel_pairs.hpp"

namespace buoy {

namespace {

// g_i = sum_j V_j grad W_ij over the fluid, and with `boundary` over the walls and bodies too
// (V_b = psi_b / rho0).
template <class Kernels>
void colour_gradients_of(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, bool boundary, SurfaceNormals& out) {
    out.resize(fluid.size());
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;  // coincident particles: no direction
    const float inv_rho0 = 1.0f / params.rest_density;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* rho = fluid.density.data();
    const BodyBoundary* body = sets.has_bodies() ? sets.bodies : nullptr;

#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float xi = x[i], yi = y[i], zi = z[i];
        float gx = 0.0f, gy = 0.0f, gz = 0.0f;  // grad c_i
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                           [&](uint32_t j, float dx, float dy, float dz, float r2) {
                               if (r2 < r2_min) return;
                               const float g = m / rho[j] * Kernels::grad_over_r(k, std::sqrt(r2));
                               gx += g * dx, gy += g * dy, gz += g * dz;
                           });
        auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells) {
            const float* psi = set.psi.data();
            for_each_neighbour(sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi,
                               zi, k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                                   if (r2 < r2_min) return;
                                   const float g =
                                       psi[b] * inv_rho0 * Kernels::grad_over_r(k, std::sqrt(r2));
                                   gx += g * dx, gy += g * dy, gz += g * dz;
                               });
        };
        if (boundary) add_boundary(sets.boundary, sets.boundary_cells);
        if (boundary && body) add_boundary(body->particles, *sets.body_cells);
        out.gx[i] = gx, out.gy[i] = gy, out.gz[i] = gz;
        out.colour_gradient[i] = std::sqrt(gx * gx + gy * gy + gz * gz);
    }
}

template <class Kernels>
void normals_of(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                SurfaceNormals& out) {
    colour_gradients_of<Kernels>(sets, params, fluid, true, out);
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float m = fluid.mass;
    const float threshold = kCsfNormalThreshold / k.h;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* rho = fluid.density.data();
    // The normal from the gradient smoothed over the fluid neighbours (Shepard).
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float xi = x[i], yi = y[i], zi = z[i];
        float weights = m / rho[i] * Kernels::density(k, 0.0f);
        float gx = weights * out.gx[i], gy = weights * out.gy[i], gz = weights * out.gz[i];
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                           [&](uint32_t j, float, float, float, float r2) {
                               if (j == i) return;
                               const float w = m / rho[j] * Kernels::density(k, r2);
                               weights += w;
                               gx += w * out.gx[j], gy += w * out.gy[j], gz += w * out.gz[j];
                           });
        gx /= weights, gy /= weights, gz /= weights;
        const float length = std::sqrt(gx * gx + gy * gy + gz * gz);
        const float to_unit = length > threshold ? -1.0f / length : 0.0f;
        out.nx[i] = gx * to_unit, out.ny[i] = gy * to_unit, out.nz[i] = gz * to_unit;
    }
}

template <class Kernels>
void add_csf(const NeighbourSets& sets, const FluidParams& params, SurfaceNormals& normals,
             FluidState& fluid) {
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    float* curvature = normals.curvature.data();
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;
    // Below a twentieth of a full support's tangential moment (2) a particle has too few
    // neighbours with a normal to tell its curvature: a lone drop of a few particles.
    const float min_moment = 0.1f;
    const float two_sigma = 2.0f * params.surface_tension;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float* nx = normals.nx.data();
    const float* ny = normals.ny.data();
    const float* nz = normals.nz.data();

#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float nxi = nx[i], nyi = ny[i], nzi = nz[i];
        curvature[i] = 0.0f;
        if (nxi == 0.0f && nyi == 0.0f && nzi == 0.0f) continue;  // no normal: no curvature
        const float xi = x[i], yi = y[i], zi = z[i];
        float divergence = 0.0f, moment = 0.0f;
        for_each_neighbour(
            sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
            [&](uint32_t j, float dx, float dy, float dz, float r2) {
                if (r2 < r2_min) return;
                if (nx[j] == 0.0f && ny[j] == 0.0f && nz[j] == 0.0f) return;
                const float v_grad = m / rho[j] * Kernels::grad_over_r(k, std::sqrt(r2));
                // (dx, dy, dz) = x_i - x_j, so grad W_ij = W'/r (dx, dy, dz); its part in the
                // tangent plane of i:
                const float along = nxi * dx + nyi * dy + nzi * dz;
                const float tx = dx - along * nxi, ty = dy - along * nyi, tz = dz - along * nzi;
                divergence +=
                    v_grad * ((nx[j] - nxi) * tx + (ny[j] - nyi) * ty + (nz[j] - nzi) * tz);
                moment -= v_grad * (r2 - along * along);
            });
        curvature[i] = moment > min_moment ? 2.0f * divergence / moment : 0.0f;
    }
    // The curvature smoothed over the neighbours with a normal (Shepard), then the force.
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float nxi = nx[i], nyi = ny[i], nzi = nz[i];
        if (nxi == 0.0f && nyi == 0.0f && nzi == 0.0f) continue;  // no normal: no force
        const float xi = x[i], yi = y[i], zi = z[i];
        float weights = m / rho[i] * Kernels::density(k, 0.0f);
        float sum = weights * curvature[i];
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                           [&](uint32_t j, float, float, float, float r2) {
                               if (j == i) return;
                               if (nx[j] == 0.0f && ny[j] == 0.0f && nz[j] == 0.0f) return;
                               const float w = m / rho[j] * Kernels::density(k, r2);
                               weights += w, sum += w * curvature[j];
                           });
        const float smooth = sum / weights;
        // grad c_i = -|grad c_i| n_i
        const float s = -two_sigma * smooth * normals.colour_gradient[i] / rho[i];
        fluid.ax[i] += s * nxi, fluid.ay[i] += s * nyi, fluid.az[i] += s * nzi;
    }
}

// Akinci et al. 2013, eq. 2 (the cohesion spline) and eq. 7 (the adhesion kernel) over the
// support radius h, their constants taken once.
struct AkinciKernels {
    float h, cohesion_scale, cohesion_offset, adhesion_scale;
    explicit AkinciKernels(float support)
        : h(support),
          cohesion_scale(float(32.0 / (3.14159265358979 * std::pow(double(support), 9.0)))),
          cohesion_offset(float(std::pow(double(support), 6.0) / 64.0)),
          adhesion_scale(float(0.007 / std::pow(double(support), 3.25))) {}
    float cohesion(float r) const {
        if (r > h || r <= 0.0f) return 0.0f;
        const float d = (h - r) * (h - r) * (h - r) * r * r * r;
        return cohesion_scale * (2.0f * r > h ? d : 2.0f * d - cohesion_offset);
    }
    float adhesion(float r) const {
        if (2.0f * r <= h || r > h) return 0.0f;
        return adhesion_scale * std::pow(-4.0f * r * r / h + 6.0f * r - 2.0f * h, 0.25f);
    }
};

void add_akinci(const NeighbourSets& sets, const FluidParams& params, const SurfaceNormals& colour,
                FluidState& fluid) {
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float m = fluid.mass;
    const float h = k.h;
    const AkinciKernels kernels(h);
    const float r2_min = 1e-12f * k.h2;
    const float gamma = params.surface_tension, beta = params.adhesion;
    const float two_rho0 = 2.0f * params.rest_density;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float* gx = colour.gx.data();
    const float* gy = colour.gy.data();
    const float* gz = colour.gz.data();
    const BodyBoundary* body = sets.has_bodies() ? sets.bodies : nullptr;

#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float xi = x[i], yi = y[i], zi = z[i];
        float ax = 0.0f, ay = 0.0f, az = 0.0f;
        if (gamma > 0.0f)
            for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                               [&](uint32_t j, float dx, float dy, float dz, float r2) {
                                   if (r2 < r2_min) return;
                                   const float r = std::sqrt(r2);
                                   // Eq. 5's symmetric correction K_ij, times eqs. 1 and 4 over
                                   // m_i, with n = h g (eq. 3): a_i += K_ij (-gamma m_j C x_ij / r
                                   // - gamma h (g_i - g_j)).
                                   const float correction = two_rho0 / (rho[i] + rho[j]);
                                   const float pull = -gamma * m * kernels.cohesion(r) / r;
                                   const float curve = -gamma * h;
                                   ax += correction * (pull * dx + curve * (gx[i] - gx[j]));
                                   ay += correction * (pull * dy + curve * (gy[i] - gy[j]));
                                   az += correction * (pull * dz + curve * (gz[i] - gz[j]));
                               });
        // Eq. 6 over m_i: a_i += -beta psi_b A x_ib / r, towards the walls and bodies.
        auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells) {
            const float* psi = set.psi.data();
            for_each_neighbour(sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi,
                               zi, k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                                   if (r2 < r2_min) return;
                                   const float r = std::sqrt(r2);
                                   const float s = -beta * psi[b] * kernels.adhesion(r) / r;
                                   ax += s * dx, ay += s * dy, az += s * dz;
                               });
        };
        if (beta > 0.0f) {
            add_boundary(sets.boundary, sets.boundary_cells);
            if (body) add_boundary(body->particles, *sets.body_cells);
        }
        fluid.ax[i] += ax, fluid.ay[i] += ay, fluid.az[i] += az;
    }
}

}  // namespace

void compute_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, SurfaceNormals& colour) {
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        colour_gradients_of<decltype(kernels)>(sets, params, fluid, false, colour);
    });
}

void add_akinci_accelerations(const NeighbourSets& sets, const FluidParams& params,
                              const SurfaceNormals& colour, FluidState& fluid) {
    add_akinci(sets, params, colour, fluid);
}

void compute_surface_normals(const NeighbourSets& sets, const FluidParams& params,
                             const FluidState& fluid, SurfaceNormals& normals) {
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        normals_of<decltype(kernels)>(sets, params, fluid, normals);
    });
}

void add_csf_accelerations(const NeighbourSets& sets, const FluidParams& params,
                           SurfaceNormals& normals, FluidState& fluid) {
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        add_csf<decltype(kernels)>(sets, params, normals, fluid);
    });
}

}  // namespace buoy
