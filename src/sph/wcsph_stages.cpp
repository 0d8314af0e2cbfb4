#include "sph/wcsph_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sph/boundary_terms.hpp"
#include "sph/equation_of_state.hpp"
#include "sph/kernel_pairs.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

namespace {

// d rho_i / dt of the continuity density (ContinuityRate in wcsph_stages.hpp gives the terms
// and their sources).
template <class Kernels>
float density_rate(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                   size_t i) {
    const KernelConstants& k = params.kernel;
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;  // coincident particles: no direction
    const float* rho = sets.continuity.density;
    const float two_diffusion = 2.0f * params.diffusion;
    const glm::vec3 hydrostatic = params.diffusion_hydrostatic * params.gravity;
    const float xi = fluid.x[i], yi = fluid.y[i], zi = fluid.z[i];
    const float vxi = fluid.vx[i], vyi = fluid.vy[i], vzi = fluid.vz[i];
    const float rhoi = rho ? rho[i] : 0.0f;
    float rate = 0.0f;
    for_each_neighbour(
        sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(), xi, yi, zi,
        k.h2, [&](uint32_t j, float dx, float dy, float dz, float r2) {
            if (r2 < r2_min) return;
            const float grad = Kernels::grad_over_r(k, std::sqrt(r2));
            const float approach =
                (vxi - fluid.vx[j]) * dx + (vyi - fluid.vy[j]) * dy + (vzi - fluid.vz[j]) * dz;
            const float hydro = hydrostatic.x * dx + hydrostatic.y * dy + hydrostatic.z * dz;
            const float diffusion =
                rho ? two_diffusion * (m / rho[j]) * (rhoi - rho[j] - hydro) : 0.0f;
            rate += (m * approach + diffusion) * grad;
        });
    auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells, const float* ux,
                            const float* uy, const float* uz) {
        for_each_neighbour(sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi, zi,
                           k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                               if (r2 < r2_min) return;
                               const float grad = Kernels::grad_over_r(k, std::sqrt(r2));
                               const float approach = (vxi - (ux ? ux[b] : 0.0f)) * dx +
                                                      (vyi - (uy ? uy[b] : 0.0f)) * dy +
                                                      (vzi - (uz ? uz[b] : 0.0f)) * dz;
                               rate += set.psi[b] * approach * grad;
                           });
    };
    add_boundary(sets.boundary, sets.boundary_cells, nullptr, nullptr, nullptr);
    if (sets.has_bodies()) {
        const BodyBoundary& body = *sets.bodies;
        add_boundary(body.particles, *sets.body_cells, body.vx.data(), body.vy.data(),
                     body.vz.data());
    }
    return rate;
}

template <class Kernels>
void sum_density(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid) {
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* bx = sets.boundary.x.data();
    const float* by = sets.boundary.y.data();
    const float* bz = sets.boundary.z.data();
    const float* psi = sets.boundary.psi.data();
    float* rho = fluid.density.data();
    uint16_t* count_out = fluid.neighbours.data();
    const BoundaryParticles* body = sets.has_bodies() ? &sets.bodies->particles : nullptr;
    const float* body_psi = body ? body->psi.data() : nullptr;
    const ContinuityRate& continuity = sets.continuity;

#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float xi = x[i], yi = y[i], zi = z[i];
        float fluid_sum = 0.0f, boundary_sum = 0.0f;
        int count = 0;
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                           [&](uint32_t, float, float, float, float r2) {
                               fluid_sum += Kernels::density(k, r2);
                               ++count;
                           });
        for_each_neighbour(sets.grid, sets.boundary_cells, bx, by, bz, xi, yi, zi, k.h2,
                           [&](uint32_t b, float, float, float, float r2) {
                               boundary_sum += psi[b] * Kernels::density(k, r2);
                               ++count;
                           });
        if (body) {
            for_each_neighbour(sets.grid, *sets.body_cells, body->x.data(), body->y.data(),
                               body->z.data(), xi, yi, zi, k.h2,
                               [&](uint32_t b, float, float, float, float r2) {
                                   boundary_sum += body_psi[b] * Kernels::density(k, r2);
                                   ++count;
                               });
        }
        rho[i] = fluid.mass * fluid_sum + boundary_sum;
        count_out[i] = uint16_t(std::min(count - 1, 65535));  // self is not a neighbour
        if (continuity.on()) continuity.rate[i] = density_rate<Kernels>(sets, params, fluid, i);
    }
}

}  // namespace

DensityStats compute_density(const NeighbourSets& sets, const FluidParams& params,
                             FluidState& fluid) {
    if (params.simd.scalar)
        with_kernel_pair(params.kernel_pair, [&](auto kernels) {
            sum_density<decltype(kernels)>(sets, params, fluid);
        });
    else
        simd_sum_density(sets, params, fluid);
    return density_stats(params, fluid);
}

DensityStats compute_fluid_and_wall_density(const NeighbourSets& sets, const FluidParams& params,
                                            FluidState& fluid, BoundaryParticles& walls,
                                            const ParticleFloats* wall_share,
                                            BoundaryParticles* bodies) {
    if (params.simd.scalar) {
        const DensityStats stats = compute_density(sets, params, fluid);
        compute_boundary_density(sets, params, fluid, walls, wall_share);
        if (bodies) compute_boundary_density(sets, params, fluid, *bodies);
        return stats;
    }
    simd_sum_density(sets, params, fluid, &walls, wall_share ? wall_share->data() : nullptr,
                     bodies);
    return density_stats(params, fluid);
}

// One pass over the particles in blocks of kStatsBlock: each block's neighbour count, the sum
// of its compression and its largest value; the blocks folded in block order.
DensityStats density_stats(const FluidParams& params, const FluidState& fluid) {
    const size_t n = fluid.size();
    const size_t blocks = (n + kStatsBlock - 1) / kStatsBlock;
    thread_local std::vector<DensityTally> tallies;  // the caller's, grown once
    tallies.resize(blocks);
    DensityTally* out = tallies.data();  // (inside the loop `tallies` names each thread's own)
#pragma omp parallel for schedule(static)
    for (long b = 0; b < long(blocks); ++b) {
        const size_t begin = size_t(b) * kStatsBlock;
        out[b] = tally_density(params, fluid, begin, std::min(n, begin + kStatsBlock));
    }
    return density_stats_of(out, blocks, n);
}

DensityTally tally_density(const FluidParams& params, const FluidState& fluid, size_t begin,
                           size_t end) {
    const float* rho = fluid.density.data();
    const uint16_t* count = fluid.neighbours.data();
    const float rho0 = params.rest_density;
    DensityTally t;
    for (size_t i = begin; i < end; ++i) {
        t.neighbours += count[i];
        t.error += double(std::max(0.0f, rho[i] - rho0) / rho0);
        t.worst = std::max(t.worst, (rho[i] - rho0) / rho0);
    }
    return t;
}

DensityStats density_stats_of(const DensityTally* tallies, size_t blocks, size_t particles) {
    DensityStats stats;
    if (particles == 0) return stats;
    uint64_t neighbours = 0;
    double error = 0.0;
    float worst = 0.0f;
    for (size_t b = 0; b < blocks; ++b)
        neighbours += tallies[b].neighbours, error += tallies[b].error,
            worst = std::max(worst, tallies[b].worst);
    stats.mean_neighbours = double(neighbours) / double(particles);
    stats.mean_density_error = error / double(particles);
    stats.max_density_error = worst;
    return stats;
}

namespace {

// sum += sum_b psi_b W(p - x_b) over one set of boundary particles (walls or bodies).
template <class Kernels>
inline void add_boundary_share(const GridGeometry& grid, const CellRanges& cells,
                               const BoundaryParticles& set, const KernelConstants& k, float px,
                               float py, float pz, float& sum) {
    const float* psi = set.psi.data();
    for_each_neighbour(grid, cells, set.x.data(), set.y.data(), set.z.data(), px, py, pz, k.h2,
                       [&](uint32_t c, float, float, float, float r2) {
                           sum += psi[c] * Kernels::density(k, r2);
                       });
}

template <class Kernels>
void sum_boundary_density(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, BoundaryParticles& target,
                          const float* wall_share) {
    const KernelConstants& k = params.kernel;
    const long n = long(target.size());
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* tx = target.x.data();
    const float* ty = target.y.data();
    const float* tz = target.z.data();
    const BoundaryParticles* body = sets.has_bodies() ? &sets.bodies->particles : nullptr;
    float* rho = target.density.data();
#pragma omp parallel for schedule(static)
    for (long bl = 0; bl < n; ++bl) {
        const size_t b = size_t(bl);
        const float xb = tx[b], yb = ty[b], zb = tz[b];
        float fluid_sum = 0.0f, boundary_sum = 0.0f;
        bool reached = false;
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xb, yb, zb, k.h2,
                           [&](uint32_t, float, float, float, float r2) {
                               fluid_sum += Kernels::density(k, r2);
                               reached = true;
                           });
        if (!reached) {
            rho[b] = params.rest_density;  // zero pressure; no fluid feels it anyway
            continue;
        }
        if (wall_share)
            boundary_sum = wall_share[b];
        else
            add_boundary_share<Kernels>(sets.grid, sets.boundary_cells, sets.boundary, k, xb, yb,
                                        zb, boundary_sum);
        if (body)
            add_boundary_share<Kernels>(sets.grid, *sets.body_cells, *body, k, xb, yb, zb,
                                        boundary_sum);
        rho[b] = fluid.mass * fluid_sum + boundary_sum;
    }
}

}  // namespace

void compute_boundary_density(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, BoundaryParticles& target,
                              const ParticleFloats* wall_share) {
    const float* share = wall_share ? wall_share->data() : nullptr;
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        sum_boundary_density<decltype(kernels)>(sets, params, fluid, target, share);
    });
}

void compute_wall_share(const NeighbourSets& sets, const FluidParams& params,
                        ParticleFloats& share) {
    const BoundaryParticles& walls = sets.boundary;
    const KernelConstants& k = params.kernel;
    const long n = long(walls.size());
    share.assign(size_t(n), 0.0f);
    with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        using Kernels = decltype(kernels);
#pragma omp parallel for schedule(static)
        for (long bl = 0; bl < n; ++bl) {
            const size_t b = size_t(bl);
            float sum = 0.0f;
            add_boundary_share<Kernels>(sets.grid, sets.boundary_cells, walls, k, walls.x[b],
                                        walls.y[b], walls.z[b], sum);
            share[b] = sum;
        }
    });
}

void compute_pressure(const FluidParams& params, const ParticleFloats& density,
                      ParticleFloats& pressure) {
    // In blocks, so that each thread's loop vectorizes over a contiguous range.
    constexpr long kBlock = 1024;
    const long n = long(density.size()), blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
    for (long b = 0; b < blocks; ++b)
        pressures_from_densities(params, density.data(), pressure.data(), size_t(b * kBlock),
                                 size_t(std::min(n, (b + 1) * kBlock)));
}

DensityStats compute_density_and_pressure(const NeighbourSets& sets, const FluidParams& params,
                                          FluidState& fluid, BoundaryParticles& walls,
                                          const ParticleFloats* wall_share,
                                          BoundaryParticles* bodies) {
    if (params.simd.scalar) {
        const DensityStats stats =
            compute_fluid_and_wall_density(sets, params, fluid, walls, wall_share, bodies);
        compute_pressure(params, fluid.density, fluid.pressure);
        compute_pressure(params, walls.density, walls.pressure);
        if (bodies) compute_pressure(params, bodies->density, bodies->pressure);
        return stats;
    }
    const bool bodies_in_pass = bodies && sets.has_bodies();
    DensityStats stats;
    simd_sum_density(sets, params, fluid, &walls, wall_share ? wall_share->data() : nullptr, bodies,
                     true, &stats);
    if (bodies && !bodies_in_pass) compute_pressure(params, bodies->density, bodies->pressure);
    return stats;
}

namespace {

template <class Kernels>
void accelerate(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                bool pressure) {
    const KernelConstants& k = params.kernel;
    const long n = long(fluid.size());
    const float m = fluid.mass;
    const float mu = params.viscosity;
    const float sigma = params.surface_tension;
    const bool tension = params.muller_tension();
    const bool no_slip = params.no_slip;
    const float rho0 = params.rest_density;
    const float threshold2 = params.surface_threshold * params.surface_threshold;
    // Monaghan's artificial viscosity (Monaghan 1992, eq. 4.2; Becker & Teschner 2007, eq. 11):
    // Pi_ij = -nu min(u_ij . x_ij, 0) / (|x_ij|^2 + 0.01 h^2), nu = 2 alpha h_s c / (rho_i + rho_j)
    // with the smoothing length h_s = h / 2 (so alpha means what it does in those papers). It
    // acts only between approaching particles, so a fluid at rest does not feel it; it damps
    // the particle-scale noise that impacts excite in a weakly compressible fluid.
    // With Morris & Monaghan's switch alpha is each pair's alpha_ij = (alpha_i + alpha_j) / 2
    // (their eq. for the pair's coefficient; sph/viscosity_switch.hpp).
    const float* alpha = sets.artificial_alpha;
    const float alpha_hc2 =
        (alpha ? 1.0f : params.artificial_viscosity) * k.h * params.speed_of_sound;
    const bool artificial = alpha || alpha_hc2 > 0.0f;
    const float eps_h2 = 0.01f * k.h2;
    // Tiny separation below which a pair has no defined direction (coincident particles).
    const float r2_min = 1e-12f * k.h2;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* vx = fluid.vx.data();
    const float* vy = fluid.vy.data();
    const float* vz = fluid.vz.data();
    const float* rho = fluid.density.data();
    const float* p = fluid.pressure.data();
    float* ax = fluid.ax.data();
    float* ay = fluid.ay.data();
    float* az = fluid.az.data();
    const BodyBoundary* body = sets.has_bodies() ? sets.bodies : nullptr;
    const bool body_no_slip = sets.body_no_slip;

#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float xi = x[i], yi = y[i], zi = z[i];
        const float vxi = vx[i], vyi = vy[i], vzi = vz[i];
        const float rhoi = rho[i];
        const float pi_over_rho2 = p[i] / (rhoi * rhoi);
        float apx = 0.0f, apy = 0.0f, apz = 0.0f;  // pressure
        float avx = 0.0f, avy = 0.0f, avz = 0.0f;  // viscosity
        float nx = 0.0f, ny = 0.0f, nz = 0.0f;     // colour-field gradient
        float colour_laplacian = tension ? (m / rhoi) * k.poly6_laplacian(0.0f) : 0.0f;

        for_each_neighbour(
            sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
            [&](uint32_t j, float dx, float dy, float dz, float r2) {
                if (r2 < r2_min) return;
                const float r = std::sqrt(r2);
                const float d = k.h - r;
                const float rhoj = rho[j];
                const float grad = Kernels::grad_over_r(k, r);  // once per pair
                // Pressure, the symmetric (momentum- and energy-conserving) form
                // (Monaghan 1992; Becker & Teschner 2007, eq. 6):  a_i -= m
                // (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij. (Why not the design's (p_i
                // + p_j)/(2 rho_i rho_j): docs/validation.md.)
                const float fp = -m * (pi_over_rho2 + p[j] / (rhoj * rhoj)) * grad;
                apx += fp * dx, apy += fp * dy, apz += fp * dz;
                // Viscosity, Müller et al. 2003 eq. 14 with the Laplacian of eq. 22:
                //   a_i += m mu / (rho_i rho_j) (u_j - u_i) lap W_ij.
                const float fv = m * mu / (rhoi * rhoj) * k.visc_lap * d;
                const float dvx = vxi - vx[j], dvy = vyi - vy[j], dvz = vzi - vz[j];
                avx -= fv * dvx, avy -= fv * dvy, avz -= fv * dvz;
                if (artificial) {
                    const float approach = dvx * dx + dvy * dy + dvz * dz;
                    if (approach < 0.0f) {
                        // a_i -= m Pi_ij grad W_ij
                        const float nu =
                            alpha ? 0.5f * (alpha[i] + alpha[j]) * alpha_hc2 : alpha_hc2;
                        const float pi_ij = -nu / (rhoi + rhoj) * approach / (r2 + eps_h2);
                        const float fa = -m * pi_ij * grad;
                        avx += fa * dx, avy += fa * dy, avz += fa * dz;
                    }
                }
                if (tension) {
                    const float vj = m / rhoj;
                    const float g = vj * k.poly6_grad_factor(r2);
                    nx += g * dx, ny += g * dy, nz += g * dz;
                    colour_laplacian += vj * k.poly6_laplacian(r2);
                }
            });

        // Boundary particles enter like fluid particles of mass psi_b (Akinci et al. 2012,
        // eq. 5), with their own summed density and pressure (Crespo et al. 2007):
        //   a_i -= psi_b (p_i/rho_i^2 + p_b/rho_b^2) grad W_ib.
        // This is -dE/dx_i of the internal energy of fluid and walls together, so walls do
        // no net work, and a uniform pressure exerts no force next to a wall. Akinci's own
        // p_i/rho_i^2 term alone pulls such a particle into the wall, and "mirroring"
        // p_b = p_i is not a gradient and makes a still tank boil (docs/validation.md).
        // Rigid bodies' particles: the same pressure term, and viscosity against the velocity
        // of the body's surface u_b (Akinci et al. 2012, eqs. 10 and 11; the walls' u_b is 0).
        // The bodies receive the opposite forces (bodies/pressure_coupling.cpp).
        auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells,
                                const float* ux, const float* uy, const float* uz, bool viscous) {
            const float* psi_b = set.psi.data();
            const float* pb = set.pressure.data();
            const float* rhob = set.density.data();
            for_each_neighbour(
                sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi, zi, k.h2,
                [&](uint32_t b, float dx, float dy, float dz, float r2) {
                    if (r2 < r2_min) return;
                    const float r = std::sqrt(r2);
                    const float fp = boundary_pressure_factor<Kernels>(
                        k, r, psi_b[b], pi_over_rho2,
                        pressure ? pb[b] / (rhob[b] * rhob[b]) : 0.0f);
                    apx += fp * dx, apy += fp * dy, apz += fp * dz;
                    if (viscous) {
                        const float fv = boundary_viscous_factor(k, r, psi_b[b], mu, rhoi, rho0);
                        const float ubx = ux ? ux[b] : 0.0f, uby = uy ? uy[b] : 0.0f,
                                    ubz = uz ? uz[b] : 0.0f;
                        avx -= fv * (vxi - ubx), avy -= fv * (vyi - uby), avz -= fv * (vzi - ubz);
                    }
                });
        };
        if (pressure || no_slip)
            add_boundary(sets.boundary, sets.boundary_cells, nullptr, nullptr, nullptr, no_slip);
        if (body && (pressure || body_no_slip))
            add_boundary(body->particles, *sets.body_cells, body->vx.data(), body->vy.data(),
                         body->vz.data(), body_no_slip);

        float asx = 0.0f, asy = 0.0f, asz = 0.0f;
        if (tension) {
            // Müller et al. 2003, eq. 19: f = -sigma lap(c) n/|n| where |n| > threshold.
            const float n2 = nx * nx + ny * ny + nz * nz;
            if (n2 > threshold2 && n2 > 0.0f) {
                const float s = -sigma * colour_laplacian / (std::sqrt(n2) * rhoi);
                asx = s * nx, asy = s * ny, asz = s * nz;
            }
        }
        ax[i] = apx + avx + asx + params.gravity.x;
        ay[i] = apy + avy + asy + params.gravity.y;
        az[i] = apz + avz + asz + params.gravity.z;
    }
}

}  // namespace

MotionStats compute_accelerations(const NeighbourSets& sets, const FluidParams& params,
                                  FluidState& fluid, bool pressure,
                                  BodyParticleForces* onto_bodies) {
    if (!pressure) std::fill(fluid.pressure.begin(), fluid.pressure.end(), 0.0f);
    if (params.simd.scalar) {
        if (onto_bodies) onto_bodies->filled = false;
        with_kernel_pair(params.kernel_pair, [&](auto kernels) {
            accelerate<decltype(kernels)>(sets, params, fluid, pressure);
        });
        return measure_motion(fluid);
    }
    MotionStats motion;
    simd_accelerate(sets, params, fluid, pressure, &motion, onto_bodies);
    return motion;
}

namespace {

// The motion loops below run over blocks of this many particles, each block in a function
// whose arrays are declared not to alias, so that the compiler keeps each particle's values
// in registers and vectorizes the loop. Over the FluidState's vectors it could not tell the
// arrays apart and stored and reloaded every value, one particle at a time, at twice the cost
// (docs/notes/2026-12-14-performance.md).
constexpr long kMotionBlock = 1024;

// Calls block(begin, end) over [0, n) on all threads, folding each block's largest squared
// speed and acceleration and its non-finite flag into the result (max and or: any order).
template <class Block>
MotionStats for_each_motion_block(long n, Block&& block) {
    const long blocks = (n + kMotionBlock - 1) / kMotionBlock;
    float v2max = 0.0f, a2max = 0.0f;
    int bad = 0;
#pragma omp parallel for schedule(static) reduction(max : v2max, a2max) reduction(| : bad)
    for (long k = 0; k < blocks; ++k) {
        const long begin = k * kMotionBlock;
        block(begin, std::min(n, begin + kMotionBlock), v2max, a2max, bad);
    }
    return {std::sqrt(v2max), std::sqrt(a2max), bad == 0};
}

// Finite, for a sum of squares (NaN and infinity fail) and for any value.
inline bool finite_square(float v2) {
    return v2 <= std::numeric_limits<float>::max();
}
inline bool finite_value(float v) {
    return std::fabs(v) <= std::numeric_limits<float>::max();
}

void measure_block(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                   const float* __restrict vx, const float* __restrict vy,
                   const float* __restrict vz, const float* __restrict ax,
                   const float* __restrict ay, const float* __restrict az, long begin, long end,
                   float& v2max, float& a2max, int& bad) {
    float vmax = v2max, amax = a2max;
    int any_bad = 0;
#pragma omp simd reduction(max : vmax, amax) reduction(| : any_bad)
    for (long i = begin; i < end; ++i) {
        const float v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
        const float a2 = ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i];
        // & of ints, not &&: no branch in the vector loop.
        const bool ok = (int(finite_square(v2)) & int(finite_square(a2)) &
                         int(finite_value(x[i] + y[i] + z[i]))) != 0;
        any_bad |= !ok;
        vmax = ok ? std::max(vmax, v2) : vmax;
        amax = ok ? std::max(amax, a2) : amax;
    }
    v2max = vmax, a2max = amax, bad |= any_bad;
}

// v += dt a (when `accelerate`), then x += dt v, folding the speeds into v2max.
template <bool accelerate>
void advance_block(float dt, float* __restrict x, float* __restrict y, float* __restrict z,
                   float* __restrict vx, float* __restrict vy, float* __restrict vz,
                   const float* __restrict ax, const float* __restrict ay,
                   const float* __restrict az, long begin, long end, float& v2max, int& bad) {
    float vmax = v2max;
    int any_bad = 0;
#pragma omp simd reduction(max : vmax) reduction(| : any_bad)
    for (long i = begin; i < end; ++i) {
        float u = vx[i], v = vy[i], w = vz[i];
        if constexpr (accelerate) {
            u += dt * ax[i], v += dt * ay[i], w += dt * az[i];
            vx[i] = u, vy[i] = v, vz[i] = w;
        }
        const float px = x[i] + dt * u, py = y[i] + dt * v, pz = z[i] + dt * w;
        x[i] = px, y[i] = py, z[i] = pz;
        const float v2 = u * u + v * v + w * w;
        const bool ok = (int(finite_square(v2)) & int(finite_value(px + py + pz))) != 0;
        any_bad |= !ok;
        vmax = ok ? std::max(vmax, v2) : vmax;
    }
    v2max = vmax, bad |= any_bad;
}

template <bool accelerate>
MotionStats advance(float dt, FluidState& f) {
    return for_each_motion_block(long(f.size()), [&](long b, long e, float& v2, float&, int& bad) {
        advance_block<accelerate>(dt, f.x.data(), f.y.data(), f.z.data(), f.vx.data(), f.vy.data(),
                                  f.vz.data(), f.ax.data(), f.ay.data(), f.az.data(), b, e, v2,
                                  bad);
    });
}

}  // namespace

MotionStats measure_motion(const FluidState& f) {
    return for_each_motion_block(
        long(f.size()), [&](long b, long e, float& v2, float& a2, int& bad) {
            measure_block(f.x.data(), f.y.data(), f.z.data(), f.vx.data(), f.vy.data(), f.vz.data(),
                          f.ax.data(), f.ay.data(), f.az.data(), b, e, v2, a2, bad);
        });
}

void tally_motion(const FluidState& f, size_t begin, size_t end, MotionTally& tally) {
    measure_block(f.x.data(), f.y.data(), f.z.data(), f.vx.data(), f.vy.data(), f.vz.data(),
                  f.ax.data(), f.ay.data(), f.az.data(), long(begin), long(end), tally.v2max,
                  tally.a2max, tally.bad);
}

MotionStats motion_stats_of(const MotionTally* tallies, size_t blocks) {
    MotionTally all;
    for (size_t b = 0; b < blocks; ++b) {
        all.v2max = std::max(all.v2max, tallies[b].v2max);
        all.a2max = std::max(all.a2max, tallies[b].a2max);
        all.bad |= tallies[b].bad;
    }
    return {std::sqrt(all.v2max), std::sqrt(all.a2max), all.bad == 0};
}

void add_accelerations(float dt, FluidState& fluid) {
    float* __restrict vx = fluid.vx.data();
    float* __restrict vy = fluid.vy.data();
    float* __restrict vz = fluid.vz.data();
    const float* __restrict ax = fluid.ax.data();
    const float* __restrict ay = fluid.ay.data();
    const float* __restrict az = fluid.az.data();
    const long n = long(fluid.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) vx[i] += dt * ax[i], vy[i] += dt * ay[i], vz[i] += dt * az[i];
}

void advance_density(float dt, const float* rate, float floor, ParticleFloats& density) {
    float* __restrict rho = density.data();
    const float* __restrict r = rate;
    const long n = long(density.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) rho[i] = std::max(floor, rho[i] + dt * r[i]);
}

MotionStats advance_positions(float dt, FluidState& fluid) {
    return advance<false>(dt, fluid);
}

// add_accelerations then advance_positions, in one pass over the arrays (each particle's
// arithmetic is the same, so are the results).
MotionStats integrate(float dt, FluidState& fluid) {
    return advance<true>(dt, fluid);
}

}  // namespace buoy
