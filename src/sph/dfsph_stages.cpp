#include "sph/dfsph_stages.hpp"

#include <algorithm>
#include <cmath>

#include "sph/kernel_pairs.hpp"
#include "sph/reduce.hpp"
#include "sph/simd/dfsph_sums_simd.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

// Particles with fewer neighbours than this (fluid and boundary, of about 30 inside the
// fluid) are at the free surface: their density rate is not corrected, or the divergence
// solver would glue the surface together (as in Bender & Koschier's implementation).
constexpr int kSurfaceNeighbours = 20;

// The boundary mirrors kappa_i alone: psi_b kappa_i grad W_ib, as in Akinci et al. 2012 and
// Bender & Koschier's implementation, and alpha_i is derived with it. Measured in a still tank
// (docs/validation.md): stable, but the first fluid layer's pressure comes out well above
// rho0 g H. Pushing with twice kappa_i (the boundary mirroring pressure and density in the
// symmetric term, alpha derived with it), or with kappa_i + kappa_b extrapolated from the
// fluid (Shepard), kept the column jittering at 0.6 m/s, with or without under-relaxation.

// Calls fluid(j, g) with g = grad W_ij for every fluid neighbour j of (xi, yi, zi) (itself
// excluded), and boundary(psi_b, g, u_b) for every wall and body particle b in reach, with
// g = grad W_ib and u_b the velocity of the boundary there (zero for walls).
template <class Kernels, class Fluid, class Boundary>
inline void visit_gradients(const NeighbourSets& sets, const KernelConstants& k,
                            const FluidState& fluid, float xi, float yi, float zi, Fluid&& on_fluid,
                            Boundary&& on_boundary) {
    const float r2_min = 1e-12f * k.h2;  // as in compute_accelerations
    for_each_neighbour(sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                       xi, yi, zi, k.h2, [&](uint32_t j, float dx, float dy, float dz, float r2) {
                           if (r2 < r2_min) return;
                           const float g = Kernels::grad_over_r(k, std::sqrt(r2));
                           on_fluid(j, g * dx, g * dy, g * dz);
                       });
    const BoundaryParticles& walls = sets.boundary;
    for_each_neighbour(sets.grid, sets.boundary_cells, walls.x.data(), walls.y.data(),
                       walls.z.data(), xi, yi, zi, k.h2,
                       [&](uint32_t b, float dx, float dy, float dz, float r2) {
                           if (r2 < r2_min) return;
                           const float g = Kernels::grad_over_r(k, std::sqrt(r2));
                           on_boundary(walls.psi[b], g * dx, g * dy, g * dz, 0.0f, 0.0f, 0.0f);
                       });
    if (!sets.has_bodies()) return;
    const BodyBoundary& body = *sets.bodies;
    const BoundaryParticles& q = body.particles;
    for_each_neighbour(sets.grid, *sets.body_cells, q.x.data(), q.y.data(), q.z.data(), xi, yi, zi,
                       k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                           if (r2 < r2_min) return;
                           const float g = Kernels::grad_over_r(k, std::sqrt(r2));
                           on_boundary(q.psi[b], g * dx, g * dy, g * dz, body.vx[b], body.vy[b],
                                       body.vz[b]);
                       });
}

template <class Kernels>
void factor(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
            DfsphState& state) {
    const KernelConstants& k = params.kernel;
    const float m = fluid.mass;
    const long n = long(fluid.size());
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        float gx = 0.0f, gy = 0.0f, gz = 0.0f, squares = 0.0f;
        visit_gradients<Kernels>(
            sets, k, fluid, fluid.x[i], fluid.y[i], fluid.z[i],
            [&](uint32_t, float ax, float ay, float az) {
                gx += m * ax, gy += m * ay, gz += m * az;
                squares += m * m * (ax * ax + ay * ay + az * az);
            },
            [&](float psi, float ax, float ay, float az, float, float, float) {
                gx += psi * ax, gy += psi * ay, gz += psi * az;
            });
        const float denominator = gx * gx + gy * gy + gz * gz + squares;
        state.alpha[i] = denominator > 0.0f ? 1.0f / denominator : 0.0f;  // alone: no pressure
    }
}

// D rho_i / Dt = sum_j m (v_i - v_j) . grad W_ij + sum_b psi_b (v_i - v_b) . grad W_ib.
template <class Kernels>
float density_rate(const NeighbourSets& sets, const KernelConstants& k, const FluidState& fluid,
                   size_t i) {
    const float m = fluid.mass;
    const float vxi = fluid.vx[i], vyi = fluid.vy[i], vzi = fluid.vz[i];
    float rate = 0.0f;
    visit_gradients<Kernels>(
        sets, k, fluid, fluid.x[i], fluid.y[i], fluid.z[i],
        [&](uint32_t j, float ax, float ay, float az) {
            rate += m * ((vxi - fluid.vx[j]) * ax + (vyi - fluid.vy[j]) * ay +
                         (vzi - fluid.vz[j]) * az);
        },
        [&](float psi, float ax, float ay, float az, float ux, float uy, float uz) {
            rate += psi * ((vxi - ux) * ax + (vyi - uy) * ay + (vzi - uz) * az);
        });
    return rate;
}

// v_i -= dt [sum_j m (kappa_i + kappa_j) grad W_ij + sum_b psi_b kappa_i grad W_ib] for all i:
// the symmetric pressure impulse of p = kappa rho^2 (momentum-conserving between fluid
// particles), the boundary mirroring kappa_i.
template <class Kernels>
void apply_impulses(const NeighbourSets& sets, const KernelConstants& k, float dt,
                    const float* kappa, FluidState& fluid) {
    const float m = fluid.mass;
    const long n = long(fluid.size());
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const float ki = kappa[i];
        float sx = 0.0f, sy = 0.0f, sz = 0.0f;
        visit_gradients<Kernels>(
            sets, k, fluid, fluid.x[i], fluid.y[i], fluid.z[i],
            [&](uint32_t j, float ax, float ay, float az) {
                const float f = m * (ki + kappa[j]);
                sx += f * ax, sy += f * ay, sz += f * az;
            },
            [&](float psi, float ax, float ay, float az, float, float, float) {
                const float f = psi * ki;
                sx += f * ax, sy += f * ay, sz += f * az;
            });
        // Only velocities are written and only kappa is read: the loop is order-free.
        fluid.vx[i] -= dt * sx, fluid.vy[i] -= dt * sy, fluid.vz[i] -= dt * sz;
    }
}

// The passes, on the scalar reference or the SIMD path (sph/simd/dfsph_sums_simd.cpp).
template <class Kernels>
void impulses(const NeighbourSets& sets, const FluidParams& params, float dt, const float* kappa,
              FluidState& fluid) {
    if (simd_mode() == SimdMode::Scalar)
        apply_impulses<Kernels>(sets, params.kernel, dt, kappa, fluid);
    else
        simd_pressure_impulses(sets, params, dt, kappa, fluid);
}

template <class Kernels>
void density_rates(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                   float* rate) {
    if (simd_mode() != SimdMode::Scalar) return simd_density_rate(sets, params, fluid, rate);
    const long n = long(fluid.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
        rate[i] = density_rate<Kernels>(sets, params.kernel, fluid, size_t(i));
}

// The solvers' shared iteration: source[i] is the error to remove (an excess density, or a
// rate times dt), kappa = source alpha / dt^2 its correction, accumulated into total.
template <class Kernels, class Measure>
SolveStats iterate(const NeighbourSets& sets, const FluidParams& params, float dt, float tolerance,
                   int min_iterations, int max_iterations, std::vector<float>& total,
                   FluidState& fluid, DfsphState& state, Measure&& measure) {
    const long n = long(fluid.size());
    const double rho0 = params.rest_density;
    SolveStats stats;
    if (n == 0) return stats;
    auto error = [&] {
        measure();
        return deterministic_sum(size_t(n), [&](size_t i) { return double(state.source[i]); }) /
               (double(n) * rho0);
    };
    stats.mean_error = error();
    const float inv_dt2 = 1.0f / (dt * dt);
    while (stats.iterations < max_iterations &&
           (stats.iterations < min_iterations || stats.mean_error > tolerance)) {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) {
            state.source[i] *= state.alpha[i] * inv_dt2;  // now this iteration's kappa
            total[i] += state.source[i];
            state.applied[i] += state.source[i];
        }
        impulses<Kernels>(sets, params, dt, state.source.data(), fluid);
        stats.mean_error = error();
        ++stats.iterations;
    }
    return stats;
}

}  // namespace

float lattice_alpha(const FluidParams& params) {
    const float s = params.spacing, h = params.kernel.h;
    const int r = int(std::ceil(h / s));
    const double squares = with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        double sum = 0.0;
        for (int i = -r; i <= r; ++i)
            for (int j = -r; j <= r; ++j)
                for (int k = -r; k <= r; ++k) {
                    const float d = s * std::sqrt(float(i * i + j * j + k * k));
                    if (d <= 0.0f || d >= h) continue;
                    const double g = double(params.mass) *
                                     double(decltype(kernels)::grad_over_r(params.kernel, d)) *
                                     double(d);
                    sum += g * g;
                }
        return sum;
    });
    return squares > 0.0 ? float(1.0 / squares) : 0.0f;
}

void compute_dfsph_factor(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, DfsphState& state) {
    state.resize(fluid.size());
    if (simd_mode() != SimdMode::Scalar)
        simd_dfsph_factor(sets, params, fluid, state.alpha.data());
    else
        with_kernel_pair(params.kernel_pair, [&](auto kernels) {
            factor<decltype(kernels)>(sets, params, fluid, state);
        });
    if (state.alpha_cap <= 0.0f) return;
    const long n = long(fluid.size());
    const float cap = state.alpha_cap;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) state.alpha[size_t(i)] = std::min(state.alpha[size_t(i)], cap);
}

SolveStats solve_divergence(const NeighbourSets& sets, const FluidParams& params, float dt,
                            const DfsphDef& settings, FluidState& fluid, DfsphState& state) {
    return with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        using Kernels = decltype(kernels);
        const long n = long(fluid.size());
        std::vector<float>& total = state.kappa_divergence;
        // The divergence solve opens the step: what it applies starts the step's pressure.
        if (settings.warm_start) {
            // Half of last step's kappa, as in Bender & Koschier's implementation: the full
            // one overshoots where the flow has changed.
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) state.applied[i] = 0.5f * total[i];
            impulses<Kernels>(sets, params, dt, state.applied.data(), fluid);
        } else {
            std::fill(state.applied.begin(), state.applied.end(), 0.0f);
        }
        std::fill(total.begin(), total.end(), 0.0f);
        // Error: dt max(0, D rho / Dt), compression only, not at the free surface.
        auto measure = [&] {
            density_rates<Kernels>(sets, params, fluid, state.source.data());
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) {
                const bool inside = fluid.neighbours[i] >= kSurfaceNeighbours;
                state.source[i] = inside ? dt * std::max(0.0f, state.source[i]) : 0.0f;
            }
        };
        return iterate<Kernels>(sets, params, dt, settings.divergence_tolerance, 1,
                                settings.max_iterations, total, fluid, state, measure);
    });
}

SolveStats solve_density(const NeighbourSets& sets, const FluidParams& params, float dt,
                         const DfsphDef& settings, FluidState& fluid, DfsphState& state) {
    return with_kernel_pair(params.kernel_pair, [&](auto kernels) {
        using Kernels = decltype(kernels);
        const long n = long(fluid.size());
        const float rho0 = params.rest_density;
        std::vector<float>& total = state.kappa_density;
        if (settings.warm_start) {
            impulses<Kernels>(sets, params, dt, total.data(), fluid);
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) state.applied[i] += total[i];
        }
        std::fill(total.begin(), total.end(), 0.0f);
        // Error: the density predicted after dt above rest, rho_i + dt D rho_i / Dt - rho0.
        auto measure = [&] {
            density_rates<Kernels>(sets, params, fluid, state.source.data());
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) {
                const float predicted = fluid.density[i] + dt * state.source[i];
                state.source[i] = std::max(0.0f, predicted - rho0);
            }
        };
        return iterate<Kernels>(sets, params, dt, settings.density_tolerance,
                                settings.min_iterations, settings.max_iterations, total, fluid,
                                state, measure);
    });
}

}  // namespace buoy
