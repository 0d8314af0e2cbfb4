#include "sph/surface_tension.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sph/kernel_pairs.hpp"
#include "sph/simd/surface_sums_simd.hpp"

namespace buoy {

namespace {

// g_i = sum_j V_j grad W_ij over the fluid with V_j = m / rho_j (Akinci's), or with `csf` with
// V_j = m / rho0 and over the walls and bodies too (V_b = psi_b / rho0).
template <class Kernels>
void colour_gradients_of(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, bool csf, SurfaceNormals& out) {
    out.resize(fluid.size(), false);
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
                               const float v = csf ? m * inv_rho0 : m / rho[j];
                               const float g = v * Kernels::grad_over_r(k, std::sqrt(r2));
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
        if (csf) add_boundary(sets.boundary, sets.boundary_cells);
        if (csf && body) add_boundary(body->particles, *sets.body_cells);
        out.gx[i] = gx, out.gy[i] = gy, out.gz[i] = gz;
        out.colour_gradient[i] = std::sqrt(gx * gx + gy * gy + gz * gz);
    }
}

// Visits particle i and each of its fluid neighbours j with the Shepard weight V_j W_ij (V_j =
// m / rho0, CSF's volumes), and returns the sum of the weights of those `take(j, w)` takes
// (returns true for): the denominator of the smoothed value sum_j w f_j / sum_j w.
template <class Kernels, class Take>
float shepard_weights(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                      size_t i, Take&& take) {
    const KernelConstants& k = params.kernel;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float volume = fluid.mass / params.rest_density;
    float weights = 0.0f;
    const float own = volume * Kernels::density(k, 0.0f);
    if (take(uint32_t(i), own)) weights += own;
    for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, x[i], y[i], z[i], k.h2,
                       [&](uint32_t j, float, float, float, float r2) {
                           if (j == i) return;
                           const float w = volume * Kernels::density(k, r2);
                           if (take(j, w)) weights += w;
                       });
    return weights;
}

// The normal from the gradient smoothed over the fluid neighbours (Shepard), for the band's
// particles (find_surface_band: the others have none).
template <class Kernels>
void band_normals_of(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                     SurfaceNormals& out) {
    const KernelConstants& k = params.kernel;
    const float threshold = kCsfNormalThreshold / k.h;
    const long count = long(out.band.size());
#pragma omp parallel for schedule(static)
    for (long b = 0; b < count; ++b) {
        const size_t i = out.band[size_t(b)];
        float gx = 0.0f, gy = 0.0f, gz = 0.0f;
        const float weights =
            shepard_weights<Kernels>(sets, params, fluid, i, [&](uint32_t j, float w) {
                gx += w * out.gx[j], gy += w * out.gy[j], gz += w * out.gz[j];
                return true;
            });
        gx /= weights, gy /= weights, gz /= weights;
        const float length = std::sqrt(gx * gx + gy * gy + gz * gz);
        const float to_unit = length > threshold ? -1.0f / length : 0.0f;
        out.nx[i] = gx * to_unit, out.ny[i] = gy * to_unit, out.nz[i] = gz * to_unit;
    }
}

// kappa_i from the normals, then a_i -= 2 sigma <kappa>_i |g_i| n_i / rho0, over the band.
template <class Kernels>
void add_csf(const NeighbourSets& sets, const FluidParams& params, SurfaceNormals& normals,
             FluidState& fluid) {
    const KernelConstants& k = params.kernel;
    const long count = long(normals.band.size());
    const uint32_t* band = normals.band.data();
    float* curvature = normals.curvature.data();
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;
    const float two_sigma = 2.0f * params.surface_tension;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float volume = m / params.rest_density;
    const float* nx = normals.nx.data();
    const float* ny = normals.ny.data();
    const float* nz = normals.nz.data();

#pragma omp parallel for schedule(static)
    for (long b = 0; b < count; ++b) {
        const size_t i = band[b];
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
                const float v_grad = volume * Kernels::grad_over_r(k, std::sqrt(r2));
                // (dx, dy, dz) = x_i - x_j, so grad W_ij = W'/r (dx, dy, dz); its part in the
                // tangent plane of i:
                const float along = nxi * dx + nyi * dy + nzi * dz;
                const float tx = dx - along * nxi, ty = dy - along * nyi, tz = dz - along * nzi;
                divergence +=
                    v_grad * ((nx[j] - nxi) * tx + (ny[j] - nyi) * ty + (nz[j] - nzi) * tz);
                moment -= v_grad * (r2 - along * along);
            });
        curvature[i] = moment > kCsfMinMoment ? 2.0f * divergence / moment : 0.0f;
    }
    // The curvature smoothed over the neighbours with a normal (Shepard), then the force.
#pragma omp parallel for schedule(static)
    for (long b = 0; b < count; ++b) {
        const size_t i = band[b];
        const float nxi = nx[i], nyi = ny[i], nzi = nz[i];
        if (nxi == 0.0f && nyi == 0.0f && nzi == 0.0f) continue;  // no normal: no force
        float sum = 0.0f;
        const float weights =
            shepard_weights<Kernels>(sets, params, fluid, i, [&](uint32_t j, float w) {
                if (nx[j] == 0.0f && ny[j] == 0.0f && nz[j] == 0.0f) return false;
                sum += w * curvature[j];
                return true;
            });
        const float smooth = sum / weights;
        // grad c_i = -|grad c_i| n_i
        const float s = -two_sigma * smooth * normals.colour_gradient[i] / params.rest_density;
        fluid.ax[i] += s * nxi, fluid.ay[i] += s * nyi, fluid.az[i] += s * nzi;
    }
}

}  // namespace

void add_akinci_accelerations(const NeighbourSets& sets, const FluidParams& params,
                              std::span<const float> body_adhesion, const SurfaceNormals& colour,
                              FluidState& fluid) {
    if (!params.simd.scalar) return simd_add_akinci(sets, params, body_adhesion, colour, fluid);
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float m = fluid.mass;
    const float h = k.h;
    const AkinciKernels kernels(h);
    const float r2_min = 1e-12f * k.h2;
    const float gamma = params.surface_tension, walls_beta = params.adhesion;
    const float two_rho0 = 2.0f * params.rest_density;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float* gx = colour.gx.data();
    const float* gy = colour.gy.data();
    const float* gz = colour.gz.data();
    const BodyBoundary* body = sets.has_bodies() ? sets.bodies : nullptr;
    const bool bodies_adhere = body && std::any_of(body_adhesion.begin(), body_adhesion.end(),
                                                   [](float b) { return b > 0; });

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
        auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells,
                                auto beta_of) {
            const float* psi = set.psi.data();
            for_each_neighbour(sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi,
                               zi, k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                                   if (r2 < r2_min) return;
                                   const float r = std::sqrt(r2);
                                   const float s = -beta_of(b) * psi[b] * kernels.adhesion(r) / r;
                                   ax += s * dx, ay += s * dy, az += s * dz;
                               });
        };
        if (walls_beta > 0.0f)
            add_boundary(sets.boundary, sets.boundary_cells, [&](uint32_t) { return walls_beta; });
        if (bodies_adhere)
            add_boundary(body->particles, *sets.body_cells,
                         [&](uint32_t b) { return body_adhesion[body->body[b]]; });
        fluid.ax[i] += ax, fluid.ay[i] += ay, fluid.az[i] += az;
    }
}

void add_akinci_adhesion_onto_bodies(const NeighbourSets& sets, const FluidParams& params,
                                     std::span<const float> body_adhesion, const FluidState& fluid,
                                     float* fx, float* fy, float* fz) {
    if (!sets.has_bodies()) return;
    const BodyBoundary& body = *sets.bodies;
    const KernelConstants& k = params.kernel;
    const AkinciKernels kernels(k.h);
    const float r2_min = 1e-12f * k.h2;
    const float m = fluid.mass;
    const long n = long(body.size());
    const BoundaryParticles& q = body.particles;
#pragma omp parallel for schedule(static)
    for (long bl = 0; bl < n; ++bl) {
        const size_t b = size_t(bl);
        const float beta = body_adhesion[body.body[b]];
        if (!(beta > 0.0f)) continue;
        const float scale = m * beta * q.psi[b];
        float sx = 0.0f, sy = 0.0f, sz = 0.0f;
        // (dx, dy, dz) = x_b - x_i = -x_ib: the body particle is pulled towards the fluid.
        for_each_neighbour(sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(),
                           fluid.z.data(), q.x[b], q.y[b], q.z[b], k.h2,
                           [&](uint32_t, float dx, float dy, float dz, float r2) {
                               if (r2 < r2_min) return;
                               const float r = std::sqrt(r2);
                               const float s = -scale * kernels.adhesion(r) / r;
                               sx += s * dx, sy += s * dy, sz += s * dz;
                           });
        fx[b] += sx, fy[b] += sy, fz[b] += sz;
    }
}

void find_surface_band(const NeighbourSets& sets, const KernelConstants& k, const FluidState& fluid,
                       SurfaceNormals& out) {
    const long n = long(fluid.size());
    // The smoothed gradient is a mean with positive weights, no longer than the longest of the
    // gradients it averages: where no neighbour's |g| comes near the threshold (the interior),
    // there is no normal. The margin is far above the mean's rounding, so the band holds
    // every particle that can have one.
    const float near_threshold = kCsfNormalThreshold / k.h * (1.0f - 1e-4f);
    uint8_t* steep = out.steep.data();
    uint8_t* in_band = out.in_band.data();
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il)
        steep[il] = out.colour_gradient[size_t(il)] >= near_threshold ? 1 : 0;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    // Whether a particle is in the band depends on its query cell alone: found once for each
    // run of particles of one cell, in blocks of fixed size.
    constexpr long kBlock = 256;
#pragma omp parallel for schedule(static)
    for (long block = 0; block < (n + kBlock - 1) / kBlock; ++block) {
        CellCoords cell{-1, -1, -1};
        uint8_t near_surface = 0;
        for (long il = block * kBlock; il < std::min(n, (block + 1) * kBlock); ++il) {
            const size_t i = size_t(il);
            if (const CellCoords c = query_cell(sets.grid, x[i], y[i], z[i]); !(c == cell)) {
                cell = c;
                near_surface = 0;
                for_each_neighbour_run(
                    sets.grid, sets.fluid_cells, x[i], y[i], z[i],
                    [&](uint32_t begin, uint32_t end) {
                        near_surface = near_surface || std::memchr(steep + begin, 1, end - begin);
                    });
            }
            in_band[i] = near_surface;
        }
    }
    out.band.clear();
    for (size_t i = 0; i < size_t(n); ++i)
        if (in_band[i]) out.band.push_back(uint32_t(i));
    for (auto* a : {&out.nx, &out.ny, &out.nz, &out.curvature})
        std::fill(a->begin(), a->end(), 0.0f);
}

void compute_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, SurfaceNormals& colour) {
    if (!params.simd.scalar) return simd_colour_gradients(sets, params, fluid, false, colour);
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        colour_gradients_of<decltype(kernels)>(sets, params, fluid, false, colour);
    });
}

void compute_surface_normals(const NeighbourSets& sets, const FluidParams& params,
                             const FluidState& fluid, SurfaceNormals& normals,
                             const GhostUpdate* update_ghosts) {
    normals.resize(fluid.size(), true);
    auto gradients_found = [&] {
        if (update_ghosts)
            (*update_ghosts)({normals.gx.data(), normals.gy.data(), normals.gz.data(),
                              normals.colour_gradient.data()});
    };
    auto normals_found = [&] {
        if (update_ghosts)
            (*update_ghosts)({normals.nx.data(), normals.ny.data(), normals.nz.data()});
    };
    if (params.simd.scalar) {
        with_kernel_pair(params.kernel_pair, [&](auto kernels) {
            colour_gradients_of<decltype(kernels)>(sets, params, fluid, true, normals);
            gradients_found();
            find_surface_band(sets, params.kernel, fluid, normals);
            band_normals_of<decltype(kernels)>(sets, params, fluid, normals);
            normals_found();
        });
        return;
    }
    simd_colour_gradients(sets, params, fluid, true, normals);
    gradients_found();
    find_surface_band(sets, params.kernel, fluid, normals);
    simd_band_normals(sets, params, fluid, normals);
    normals_found();
}

void add_csf_accelerations(const NeighbourSets& sets, const FluidParams& params,
                           SurfaceNormals& normals, FluidState& fluid) {
    if (!params.simd.scalar) return simd_add_csf(sets, params, normals, fluid);
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        add_csf<decltype(kernels)>(sets, params, normals, fluid);
    });
}

}  // namespace buoy
