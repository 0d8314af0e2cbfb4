// SIMD surface-tension passes: CSF's colour gradient, normals, curvature and force, and
// Akinci et al. 2013's cohesion and adhesion, compiled once per Highway target
// (foreach_target.h re-includes this file) and dispatched at run time. The formulas, and the
// papers and equations they come from, are those of the scalar reference in
// sph/surface_tension.cpp; here one particle at a time takes Lanes(d) candidate neighbours
// per instruction over the contiguous runs of the cell-sorted arrays around it
// (sph/simd/simd_kernels-inl.h). No sum is shared between two particles, so a particle's
// results do not depend on how the particles are split between threads.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/surface_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/scratch_arrays.hpp"
#include "sph/simd/simd_dispatch.hpp"
#include "sph/simd/simd_kernels-inl.h"
#include "sph/simd/surface_sums_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The runs of the fluid, the walls and the bodies around a particle, found again only when
// its query cell differs from the last one's (the particles of a cell are consecutive).
struct RunsAround {
    CellCoords cell{-1, -1, -1};
    NeighbourRuns fluid, walls, bodies;

    HWY_INLINE void update(const NeighbourSets& sets, float px, float py, float pz, bool boundary) {
        const CellCoords c = query_cell(sets.grid, px, py, pz);
        if (c == cell) return;
        cell = c;
        fluid = neighbour_runs(sets.grid, sets.fluid_cells, px, py, pz);
        if (!boundary) return;
        walls = neighbour_runs(sets.grid, sets.boundary_cells, px, py, pz);
        if (sets.has_bodies()) bodies = neighbour_runs(sets.grid, *sets.body_cells, px, py, pz);
    }
};

// m / rho_j for the lanes at j.
template <class D>
HWY_INLINE hn::Vec<D> fluid_volumes(D d, hn::Vec<D> m, const float* rho, size_t j) {
    return hn::Mul(m, reciprocal(d, hn::LoadU(d, rho + j)));
}

// The lanes at j whose particle has a normal (any component non-zero).
template <class D>
HWY_INLINE hn::Mask<D> with_normal(D d, const SurfaceNormals& s, size_t j) {
    const hn::Vec<D> zero = hn::Zero(d);
    return hn::Or(hn::Or(hn::Ne(hn::LoadU(d, s.nx.data() + j), zero),
                         hn::Ne(hn::LoadU(d, s.ny.data() + j), zero)),
                  hn::Ne(hn::LoadU(d, s.nz.data() + j), zero));
}

// The fluid pairs of the x-column [begin, end), each once: g_i += V_j grad W_ij and g_j +=
// V_i grad W_ji = -V_i grad W_ij (V = m / rho), into gx, gy, gz (the neighbours' shares into
// the owned columns, add_to_lanes).
template <class Kernels>
void colour_pairs_column(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, float* gx, float* gy, float* gz, size_t begin,
                         size_t end, OwnedRange owned) {
    const KernelConstants& kc = params.kernel;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float m = fluid.mass;
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t i0, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m);
            V ax[G], ay[G], az[G], volume_i[G];
            for (int q = 0; q < G; ++q) {
                ax[q] = ay[q] = az[q] = hn::Zero(d);
                volume_i[q] = hn::Set(d, m / rho[i0 + size_t(q)]);
            }
            auto terms = [&](size_t j, const M* pair, const V* dx, const V* dy, const V* dz,
                             const V*, const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                const V volume_j = fluid_volumes(d, vm, rho, j);
                V jx = hn::Zero(d), jy = jx, jz = jx;
                M any = pair[0];
                for (int q = 0; q < G; ++q) {
                    if (q > 0) any = hn::Or(any, pair[q]);
                    const V grad =
                        hn::IfThenElseZero(pair[q], Kernels::grad_over_r(k, r[q], inv_r[q]));
                    const V wi = hn::Mul(volume_j, grad), wj = hn::Mul(volume_i[q], grad);
                    ax[q] = hn::MulAdd(wi, dx[q], ax[q]), jx = hn::NegMulAdd(wj, dx[q], jx);
                    ay[q] = hn::MulAdd(wi, dy[q], ay[q]), jy = hn::NegMulAdd(wj, dy[q], jy);
                    az[q] = hn::MulAdd(wi, dz[q], az[q]), jz = hn::NegMulAdd(wj, dz[q], jz);
                }
                add_to_lanes(d, any, jx, gx, j, owned);
                add_to_lanes(d, any, jy, gy, j, owned);
                add_to_lanes(d, any, jz, gz, j, owned);
            };
            for_each_forward_near_vector_of_group<G>(d, k, sets.grid, sets.fluid_cells, x, y, z, i0,
                                                     pair_visit<G>(d, 1e-12f * kc.h2, terms));
            for (int q = 0; q < G; ++q) {
                const size_t i = i0 + size_t(q);
                gx[i] += sum_lanes(d, ax[q]), gy[i] += sum_lanes(d, ay[q]);
                gz[i] += sum_lanes(d, az[q]);
            }
        });
    });
}

// g_i += sum_b psi_b / rho0 grad W_ib over the walls and the bodies' particles (filled with
// colour, so that only the surface towards the air pulls) with `boundary`, on top of the
// fluid pairs' sums in out.gx, gy, gz; then |g_i|; for [begin, end) in groups of one query
// cell.
template <class Kernels>
void colour_gradient_block(const NeighbourSets& sets, const FluidParams& params,
                           const FluidState& fluid, bool boundary, SurfaceNormals& out,
                           size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float r2_min = 1e-12f * kc.h2, inv_rho0 = 1.0f / params.rest_density;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t first, auto size) {
        constexpr int G = decltype(size)::value;
        float g[G][3];
        for (int q = 0; q < G; ++q) {
            const size_t i = first + size_t(q);
            g[q][0] = out.gx[i], g[q][1] = out.gy[i], g[q][2] = out.gz[i];
        }
        auto add_set = [&](const BoundaryParticles& set, const CellRanges& cells) {
            with_lanes_for(set.size(), [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                using M = hn::Mask<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V to_volume = hn::Set(d, inv_rho0);
                V ax[G], ay[G], az[G];
                for (int q = 0; q < G; ++q) ax[q] = ay[q] = az[q] = hn::Zero(d);
                for_each_pair_vector_of_group<G>(
                    d, k, sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), x + first,
                    y + first, z + first, r2_min,
                    [&](size_t b, const M* pair, const V* dx, const V* dy, const V* dz, const V*,
                        const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                        const V volume = hn::Mul(hn::LoadU(d, set.psi.data() + b), to_volume);
                        for (int q = 0; q < G; ++q) {
                            const V w = hn::IfThenElseZero(
                                pair[q], hn::Mul(volume, Kernels::grad_over_r(k, r[q], inv_r[q])));
                            ax[q] = hn::MulAdd(w, dx[q], ax[q]);
                            ay[q] = hn::MulAdd(w, dy[q], ay[q]);
                            az[q] = hn::MulAdd(w, dz[q], az[q]);
                        }
                    });
                for (int q = 0; q < G; ++q) {
                    g[q][0] += sum_lanes(d, ax[q]), g[q][1] += sum_lanes(d, ay[q]);
                    g[q][2] += sum_lanes(d, az[q]);
                }
            });
        };
        if (boundary) {
            add_set(sets.boundary, sets.boundary_cells);
            if (sets.has_bodies()) add_set(sets.bodies->particles, *sets.body_cells);
        }
        for (int q = 0; q < G; ++q) {
            const size_t i = first + size_t(q);
            out.gx[i] = g[q][0], out.gy[i] = g[q][1], out.gz[i] = g[q][2];
            out.colour_gradient[i] =
                std::sqrt(g[q][0] * g[q][0] + g[q][1] * g[q][1] + g[q][2] * g[q][2]);
        }
    });
}

// Calls visit(i) for the band's particles band[begin, end), with their fluid runs current.
template <class Visit>
HWY_INLINE void for_each_band_particle(const NeighbourSets& sets, const FluidState& fluid,
                                       const uint32_t* band, size_t begin, size_t end,
                                       RunsAround& runs, Visit&& visit) {
    for (size_t b = begin; b < end; ++b) {
        const size_t i = band[b];
        runs.update(sets, fluid.x[i], fluid.y[i], fluid.z[i], false);
        visit(i);
    }
}

// Calls group(first, size) over the band's particles band[begin, end) in groups of
// consecutive particles of one query cell (for_each_cell_group over each run of consecutive
// indices in the band).
template <class Group>
HWY_INLINE void for_each_band_group(const NeighbourSets& sets, const FluidState& fluid,
                                    const uint32_t* band, size_t begin, size_t end, Group&& group) {
    for (size_t b = begin; b < end;) {
        size_t run = 1;
        while (b + run < end && band[b + run] == band[b] + run) ++run;
        for_each_cell_group(sets.grid, fluid.x.data(), fluid.y.data(), fluid.z.data(), band[b],
                            band[b] + run, kMaxGroup, group);
        b += run;
    }
}

// n_i = -<g>_i / |<g>_i| where |<g>_i| h > kCsfNormalThreshold, else 0, with <g>_i the
// Shepard mean sum_j V_j W_ij g_j / sum_j V_j W_ij over the fluid (i included), for the
// band's particles band[begin, end).
template <class Kernels>
void normals_block(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                   SurfaceNormals& out, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float threshold = kCsfNormalThreshold / kc.h;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    for_each_band_group(sets, fluid, out.band.data(), begin, end, [&](size_t first, auto size) {
        constexpr int G = decltype(size)::value;
        float sums[G][4];  // the weights, then the weighted gradient
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V m = hn::Set(d, fluid.mass);
            V weights[G], sx[G], sy[G], sz[G];
            for (int q = 0; q < G; ++q) weights[q] = sx[q] = sy[q] = sz[q] = hn::Zero(d);
            for_each_near_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, x, y, z, x + first, y + first, z + first,
                [&](size_t j, const M* near, const V*, const V*, const V*, const V* r2)
                    BUOY_LAMBDA_INLINE {
                        const V volume = fluid_volumes(d, m, rho, j);
                        const V gxj = hn::LoadU(d, out.gx.data() + j);
                        const V gyj = hn::LoadU(d, out.gy.data() + j);
                        const V gzj = hn::LoadU(d, out.gz.data() + j);
                        for (int q = 0; q < G; ++q) {
                            const V w = hn::IfThenElseZero(
                                near[q], hn::Mul(volume, Kernels::density(k, r2[q])));
                            weights[q] = hn::Add(weights[q], w);
                            sx[q] = hn::MulAdd(w, gxj, sx[q]);
                            sy[q] = hn::MulAdd(w, gyj, sy[q]);
                            sz[q] = hn::MulAdd(w, gzj, sz[q]);
                        }
                    });
            for (int q = 0; q < G; ++q) {
                sums[q][0] = sum_lanes(d, weights[q]), sums[q][1] = sum_lanes(d, sx[q]);
                sums[q][2] = sum_lanes(d, sy[q]), sums[q][3] = sum_lanes(d, sz[q]);
            }
        });
        for (int q = 0; q < G; ++q) {
            const size_t i = first + size_t(q);
            const float gx = sums[q][1] / sums[q][0], gy = sums[q][2] / sums[q][0];
            const float gz = sums[q][3] / sums[q][0];
            const float length = std::sqrt(gx * gx + gy * gy + gz * gz);
            const float to_unit = length > threshold ? -1.0f / length : 0.0f;
            out.nx[i] = gx * to_unit, out.ny[i] = gy * to_unit, out.nz[i] = gz * to_unit;
        }
    });
}

// kappa_i = 2 sum_j V_j (n_j - n_i) . P_i grad W_ij / sum_j V_j (-W'_ij / r_ij) |P_i x_ij|^2
// over the fluid neighbours with a normal, for the band's particles band[begin, end) (0 for
// those without a normal, or with too small a moment).
template <class Kernels>
void curvature_block(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                     SurfaceNormals& s, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float r2_min = 1e-12f * kc.h2;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float *nx = s.nx.data(), *ny = s.ny.data(), *nz = s.nz.data();
    RunsAround runs;
    for_each_band_particle(sets, fluid, s.band.data(), begin, end, runs, [&](size_t i) {
        s.curvature[i] = 0.0f;
        if (nx[i] == 0.0f && ny[i] == 0.0f && nz[i] == 0.0f) return;  // no normal
        float divergence = 0.0f, moment = 0.0f;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V m = hn::Set(d, fluid.mass), vmin = hn::Set(d, r2_min);
            const V nxi = hn::Set(d, nx[i]), nyi = hn::Set(d, ny[i]), nzi = hn::Set(d, nz[i]);
            V div = hn::Zero(d), mom = div;
            for_each_near_vector_in(
                d, k, runs.fluid, x, y, z, x[i], y[i], z[i],
                [&](size_t j, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                    const auto pair =
                        hn::And(hn::And(near, hn::Ge(r2, vmin)), with_normal(d, s, j));
                    if (hn::AllFalse(d, pair)) return;
                    const V safe_r2 = hn::Max(r2, vmin);
                    const V inv_r = reciprocal_sqrt(d, safe_r2);
                    const V v_grad = hn::IfThenElseZero(
                        pair, hn::Mul(fluid_volumes(d, m, rho, j),
                                      Kernels::grad_over_r(k, hn::Mul(safe_r2, inv_r), inv_r)));
                    // (dx, dy, dz) = x_i - x_j; its part in i's tangent plane:
                    const V along = hn::MulAdd(nxi, dx, hn::MulAdd(nyi, dy, hn::Mul(nzi, dz)));
                    const V tx = hn::NegMulAdd(along, nxi, dx);
                    const V ty = hn::NegMulAdd(along, nyi, dy);
                    const V tz = hn::NegMulAdd(along, nzi, dz);
                    const V change =
                        hn::MulAdd(hn::Sub(hn::LoadU(d, nx + j), nxi), tx,
                                   hn::MulAdd(hn::Sub(hn::LoadU(d, ny + j), nyi), ty,
                                              hn::Mul(hn::Sub(hn::LoadU(d, nz + j), nzi), tz)));
                    div = hn::MulAdd(v_grad, change, div);
                    mom = hn::NegMulAdd(v_grad, hn::NegMulAdd(along, along, r2), mom);
                });
            divergence = sum_lanes(d, div), moment = sum_lanes(d, mom);
        });
        s.curvature[i] = moment > kCsfMinMoment ? 2.0f * divergence / moment : 0.0f;
    });
}

// a_i -= 2 sigma <kappa>_i |g_i| n_i / rho_i, with <kappa>_i the Shepard mean of the
// curvature over the fluid neighbours with a normal (i included), for the band's particles
// band[begin, end) with a normal.
template <class Kernels>
void csf_force_block(const NeighbourSets& sets, const FluidParams& params, const SurfaceNormals& s,
                     FluidState& fluid, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float two_sigma = 2.0f * params.surface_tension;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    RunsAround runs;
    for_each_band_particle(sets, fluid, s.band.data(), begin, end, runs, [&](size_t i) {
        const float nxi = s.nx[i], nyi = s.ny[i], nzi = s.nz[i];
        if (nxi == 0.0f && nyi == 0.0f && nzi == 0.0f) return;  // no normal: no force
        float weights = 0.0f, sum = 0.0f;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V m = hn::Set(d, fluid.mass);
            V w_sum = hn::Zero(d), c_sum = w_sum;
            for_each_near_vector_in(
                d, k, runs.fluid, x, y, z, x[i], y[i], z[i],
                [&](size_t j, auto near, V, V, V, V r2) BUOY_LAMBDA_INLINE {
                    const auto take = hn::And(near, with_normal(d, s, j));
                    const V w = hn::IfThenElseZero(
                        take, hn::Mul(fluid_volumes(d, m, rho, j), Kernels::density(k, r2)));
                    w_sum = hn::Add(w_sum, w);
                    c_sum = hn::MulAdd(w, hn::LoadU(d, s.curvature.data() + j), c_sum);
                });
            weights = sum_lanes(d, w_sum), sum = sum_lanes(d, c_sum);
        });
        // grad c_i = -|grad c_i| n_i
        const float f = -two_sigma * (sum / weights) * s.colour_gradient[i] / rho[i];
        fluid.ax[i] += f * nxi, fluid.ay[i] += f * nyi, fluid.az[i] += f * nzi;
    });
}

// Akinci et al. 2013, eqs. 1, 4 and 5 (add_akinci_accelerations in sph/surface_tension.cpp):
// the fluid pairs of the x-column [begin, end), each once. A pair's term
//   a_ij = K_ij (-gamma m C(r) x_ij / r - gamma h (g_i - g_j)),  K_ij = 2 rho0 / (rho_i + rho_j)
// is antisymmetric (a_ji = -a_ij): i gets it, j its opposite (owned columns, add_to_lanes),
// into ax, ay, az.
template <class Kernels>
void akinci_pairs_column(const NeighbourSets& sets, const FluidParams& params,
                         const SurfaceNormals& colour, const FluidState& fluid, float* ax,
                         float* ay, float* az, size_t begin, size_t end, OwnedRange owned) {
    const KernelConstants& kc = params.kernel;
    const AkinciKernels ak(kc.h);
    const float gamma = params.surface_tension;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float *gx = colour.gx.data(), *gy = colour.gy.data(), *gz = colour.gz.data();
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t i0, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V two_rho0 = hn::Set(d, 2.0f * params.rest_density);
            const V minus_gamma_m = hn::Set(d, -gamma * fluid.mass);
            const V curve = hn::Set(d, -gamma * kc.h);
            const V cohesion_scale = hn::Set(d, ak.cohesion_scale);
            const V cohesion_offset = hn::Set(d, ak.cohesion_offset);
            const V two = hn::Set(d, 2.0f);
            V sx[G], sy[G], sz[G], rhoi[G], gxi[G], gyi[G], gzi[G];
            for (int q = 0; q < G; ++q) {
                const size_t i = i0 + size_t(q);
                sx[q] = sy[q] = sz[q] = hn::Zero(d);
                rhoi[q] = hn::Set(d, rho[i]);
                gxi[q] = hn::Set(d, gx[i]), gyi[q] = hn::Set(d, gy[i]), gzi[q] = hn::Set(d, gz[i]);
            }
            auto terms = [&](size_t j, const M* pair, const V* dx, const V* dy, const V* dz,
                             const V*, const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                const V rhoj = hn::LoadU(d, rho + j);
                const V gxj = hn::LoadU(d, gx + j), gyj = hn::LoadU(d, gy + j);
                const V gzj = hn::LoadU(d, gz + j);
                V jx = hn::Zero(d), jy = jx, jz = jx;
                M any = pair[0];
                for (int q = 0; q < G; ++q) {
                    if (q > 0) any = hn::Or(any, pair[q]);
                    // Eq. 2: C = scale (h - r)^3 r^3, minus h^6 / 64 and doubled within h / 2.
                    const V hr = hn::Sub(k.h, r[q]);
                    const V spline =
                        hn::Mul(hn::Mul(hn::Mul(hr, hr), hr), hn::Mul(hn::Mul(r[q], r[q]), r[q]));
                    const V inner = hn::MulSub(two, spline, cohesion_offset);
                    const V cohesion =
                        hn::Mul(cohesion_scale,
                                hn::IfThenElse(hn::Gt(hn::Add(r[q], r[q]), k.h), spline, inner));
                    // Eq. 5's K_ij times eqs. 1 and 4 over m_i, n = h g (eq. 3).
                    const V correction = hn::IfThenElseZero(
                        pair[q], hn::Mul(two_rho0, reciprocal(d, hn::Add(rhoi[q], rhoj))));
                    const V pull = hn::Mul(minus_gamma_m, hn::Mul(cohesion, inv_r[q]));
                    const V cx = hn::Mul(
                        correction, hn::MulAdd(pull, dx[q], hn::Mul(curve, hn::Sub(gxi[q], gxj))));
                    const V cy = hn::Mul(
                        correction, hn::MulAdd(pull, dy[q], hn::Mul(curve, hn::Sub(gyi[q], gyj))));
                    const V cz = hn::Mul(
                        correction, hn::MulAdd(pull, dz[q], hn::Mul(curve, hn::Sub(gzi[q], gzj))));
                    sx[q] = hn::Add(sx[q], cx), jx = hn::Sub(jx, cx);
                    sy[q] = hn::Add(sy[q], cy), jy = hn::Sub(jy, cy);
                    sz[q] = hn::Add(sz[q], cz), jz = hn::Sub(jz, cz);
                }
                add_to_lanes(d, any, jx, ax, j, owned);
                add_to_lanes(d, any, jy, ay, j, owned);
                add_to_lanes(d, any, jz, az, j, owned);
            };
            for_each_forward_near_vector_of_group<G>(d, k, sets.grid, sets.fluid_cells, x, y, z, i0,
                                                     pair_visit<G>(d, 1e-12f * kc.h2, terms));
            for (int q = 0; q < G; ++q) {
                const size_t i = i0 + size_t(q);
                ax[i] += sum_lanes(d, sx[q]), ay[i] += sum_lanes(d, sy[q]);
                az[i] += sum_lanes(d, sz[q]);
            }
        });
    });
}

// Akinci et al. 2013, eq. 6 over m_i, for [begin, end): a_i += -beta psi_b A x_ib / r over the
// walls (beta the walls') and the bodies' particles (their bodies' beta, when any adheres),
// added to the fluid pairs' sums in ax, ay, az; then the whole into fluid.ax, ay, az.
template <class Kernels>
void akinci_block(const NeighbourSets& sets, const FluidParams& params, const float* body_adhesion,
                  bool bodies_adhere, const float* ax, const float* ay, const float* az,
                  FluidState& fluid, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const AkinciKernels ak(kc.h);
    const float r2_min = 1e-12f * kc.h2;
    const float walls_beta = params.adhesion;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    RunsAround runs;
    for (size_t i = begin; i < end; ++i) {
        const float px = x[i], py = y[i], pz = z[i];
        runs.update(sets, px, py, pz, true);
        float a[3] = {ax[i], ay[i], az[i]};
        // Eq. 6 over m_i: a_i += -beta psi_b A x_ib / r; beta from body_of's bodies when given.
        auto add_boundary = [&](const BoundaryParticles& set, const NeighbourRuns& set_runs,
                                const uint32_t* body_of) {
            with_lanes_for(set.size(), [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const hn::RebindToSigned<decltype(d)> di;
                const KernelVectors<decltype(d)> k(d, kc);
                const V vmin = hn::Set(d, r2_min), walls = hn::Set(d, -walls_beta);
                const V adhesion_scale = hn::Set(d, ak.adhesion_scale);
                const V four_over_h = hn::Set(d, 4.0f / kc.h), six = hn::Set(d, 6.0f);
                const V two_h = hn::Set(d, 2.0f * kc.h);
                V sx = hn::Zero(d), sy = sx, sz = sx;
                for_each_near_vector_in(
                    d, k, set_runs, set.x.data(), set.y.data(), set.z.data(), px, py, pz,
                    [&](size_t b, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                        const V safe_r2 = hn::Max(r2, vmin);
                        const V inv_r = reciprocal_sqrt(d, safe_r2);
                        const V r = hn::Mul(safe_r2, inv_r);
                        // Eq. 7 beyond h / 2: (2/h)(2r - h)(h - r) = -4 r^2 / h + 6 r - 2 h,
                        // rounded perhaps just below 0 at either end.
                        const auto pair =
                            hn::And(hn::And(near, hn::Ge(r2, vmin)), hn::Gt(hn::Add(r, r), k.h));
                        if (hn::AllFalse(d, pair)) return;
                        const V base = hn::Max(
                            hn::Sub(hn::NegMulAdd(hn::Mul(four_over_h, r), r, hn::Mul(six, r)),
                                    two_h),
                            k.zero);
                        const V kernel = hn::Mul(adhesion_scale, hn::Sqrt(hn::Sqrt(base)));
                        V minus_beta = walls;
                        if (body_of) {
                            const auto body = hn::BitCast(
                                di, hn::LoadU(hn::RebindToUnsigned<decltype(d)>(), body_of + b));
                            minus_beta = hn::Neg(hn::GatherIndex(d, body_adhesion, body));
                        }
                        const V s = hn::IfThenElseZero(
                            pair, hn::Mul(hn::Mul(minus_beta, hn::LoadU(d, set.psi.data() + b)),
                                          hn::Mul(kernel, inv_r)));
                        sx = hn::MulAdd(s, dx, sx), sy = hn::MulAdd(s, dy, sy);
                        sz = hn::MulAdd(s, dz, sz);
                    });
                a[0] += sum_lanes(d, sx), a[1] += sum_lanes(d, sy), a[2] += sum_lanes(d, sz);
            });
        };
        if (walls_beta > 0.0f) add_boundary(sets.boundary, runs.walls, nullptr);
        if (bodies_adhere)
            add_boundary(sets.bodies->particles, runs.bodies, sets.bodies->body.data());
        fluid.ax[i] += a[0], fluid.ay[i] += a[1], fluid.az[i] += a[2];
    }
}

void ColourPairsColumn(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* gx, float* gy, float* gz, size_t begin,
                       size_t end, OwnedRange owned) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        colour_pairs_column<decltype(kernels)>(sets, params, fluid, gx, gy, gz, begin, end, owned);
    });
}

void ColourGradientBlock(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, bool boundary, SurfaceNormals& out, size_t begin,
                         size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        colour_gradient_block<decltype(kernels)>(sets, params, fluid, boundary, out, begin, end);
    });
}

void NormalsBlock(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                  SurfaceNormals& out, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        normals_block<decltype(kernels)>(sets, params, fluid, out, begin, end);
    });
}

void CurvatureBlock(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                    SurfaceNormals& s, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        curvature_block<decltype(kernels)>(sets, params, fluid, s, begin, end);
    });
}

void CsfForceBlock(const NeighbourSets& sets, const FluidParams& params, const SurfaceNormals& s,
                   FluidState& fluid, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        csf_force_block<decltype(kernels)>(sets, params, s, fluid, begin, end);
    });
}

void AkinciPairsColumn(const NeighbourSets& sets, const FluidParams& params,
                       const SurfaceNormals& colour, const FluidState& fluid, float* ax, float* ay,
                       float* az, size_t begin, size_t end, OwnedRange owned) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        akinci_pairs_column<decltype(kernels)>(sets, params, colour, fluid, ax, ay, az, begin, end,
                                               owned);
    });
}

void AkinciBlock(const NeighbourSets& sets, const FluidParams& params, const float* body_adhesion,
                 bool bodies_adhere, const float* ax, const float* ay, const float* az,
                 FluidState& fluid, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        akinci_block<decltype(kernels)>(sets, params, body_adhesion, bodies_adhere, ax, ay, az,
                                        fluid, begin, end);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(ColourPairsColumn);
HWY_EXPORT(ColourGradientBlock);
HWY_EXPORT(NormalsBlock);
HWY_EXPORT(CurvatureBlock);
HWY_EXPORT(CsfForceBlock);
HWY_EXPORT(AkinciPairsColumn);
HWY_EXPORT(AkinciBlock);

void simd_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                           const FluidState& fluid, bool boundary, SurfaceNormals& out) {
    out.resize(fluid.size(), false);
    float *gx = out.gx.data(), *gy = out.gy.data(), *gz = out.gz.data();
    fill_zero({gx, gy, gz}, fluid.size());
    // The fluid pairs once each, column by column in two phases; then per particle the walls'
    // and bodies' shares and the length.
    for_each_column_of_passes(
        sets.grid, column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
            BUOY_DISPATCH(ColourPairsColumn, params.simd)
            (sets, params, fluid, gx, gy, gz, begin, end,
             owned_columns(sets.grid, sets.fluid_cells, c, c + 2));
        }));
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(ColourGradientBlock, params.simd)
        (sets, params, fluid, boundary, out, begin, end);
    });
}

void simd_band_normals(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, SurfaceNormals& out) {
    for_each_particle_block(out.band.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(NormalsBlock, params.simd)(sets, params, fluid, out, begin, end);
    });
}

void simd_add_csf(const NeighbourSets& sets, const FluidParams& params, SurfaceNormals& normals,
                  FluidState& fluid) {
    for_each_particle_block(normals.band.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(CurvatureBlock, params.simd)(sets, params, fluid, normals, begin, end);
    });
    for_each_particle_block(normals.band.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(CsfForceBlock, params.simd)(sets, params, normals, fluid, begin, end);
    });
}

void simd_add_akinci(const NeighbourSets& sets, const FluidParams& params,
                     std::span<const float> body_adhesion, const SurfaceNormals& colour,
                     FluidState& fluid) {
    const bool bodies_adhere =
        sets.has_bodies() &&
        std::any_of(body_adhesion.begin(), body_adhesion.end(), [](float b) { return b > 0; });
    const size_t n = fluid.size();
    const Scratch scratch(sets, n, 3);
    float *ax = scratch[0], *ay = scratch[1], *az = scratch[2];
    fill_zero({ax, ay, az}, n);
    // The fluid pairs once each, column by column in two phases (gamma scales them all); then
    // per particle the adhesion and the sum into the accelerations.
    if (params.surface_tension > 0.0f)
        for_each_column_of_passes(
            sets.grid, column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
                BUOY_DISPATCH(AkinciPairsColumn, params.simd)
                (sets, params, colour, fluid, ax, ay, az, begin, end,
                 owned_columns(sets.grid, sets.fluid_cells, c, c + 2));
            }));
    for_each_particle_block(n, [&](size_t begin, size_t end) {
        BUOY_DISPATCH(AkinciBlock, params.simd)
        (sets, params, body_adhesion.data(), bodies_adhere, ax, ay, az, fluid, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
