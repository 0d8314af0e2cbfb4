// SIMD surface-tension passes: CSF's colour gradient, normals, curvature and force, and
// Akinci et al. 2013's cohesion and adhesion, compiled once per Highway target
// (foreach_target.h re-includes this file) and dispatched at run time. The formulas, and the
// papers and equations they come from, are those of the scalar reference in
// sph/surface_tension.cpp; here each instruction takes Lanes(d) candidate neighbours over the
// contiguous runs of the cell-sorted arrays (sph/simd/simd_kernels-inl.h). The pair sums (the
// colour gradient, Akinci's pair terms, the walls' and bodies' shares) visit each pair once,
// in the density pass's column schedule (particle_blocks.hpp), so that every particle gets
// its shares in an order fixed by the grid; the band's passes sum each particle's neighbours
// for it alone. Either way the results do not depend on the number of threads.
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

// The fluid's runs around a particle, found again only when its query cell differs from the
// last one's (the particles of a cell are consecutive).
struct FluidRunsAround {
    CellCoords cell{-1, -1, -1};
    NeighbourRuns fluid;

    HWY_INLINE void update(const NeighbourSets& sets, float px, float py, float pz) {
        const CellCoords c = query_cell(sets.grid, px, py, pz);
        if (c == cell) return;
        cell = c;
        fluid = neighbour_runs(sets.grid, sets.fluid_cells, px, py, pz);
    }
};

// m / rho_j for the lanes at j.
template <class D>
HWY_INLINE hn::Vec<D> fluid_volumes(D d, hn::Vec<D> m, const float* rho, ptrdiff_t j) {
    return hn::Mul(m, reciprocal(d, hn::LoadU(d, rho + j)));
}

// The lanes at j whose particle has a normal (any component non-zero).
template <class D>
HWY_INLINE hn::Mask<D> with_normal(D d, const SurfaceNormals& s, ptrdiff_t j) {
    const hn::Vec<D> zero = hn::Zero(d);
    return hn::Or(hn::Or(hn::Ne(hn::LoadU(d, s.nx.data() + j), zero),
                         hn::Ne(hn::LoadU(d, s.ny.data() + j), zero)),
                  hn::Ne(hn::LoadU(d, s.nz.data() + j), zero));
}

// The fluid pairs of the x-column [begin, end), each once: g_i += V_j grad W_ij and g_j +=
// V_i grad W_ji = -V_i grad W_ij (V = m / rho, or with RestVolumes m / rho0), into gx, gy, gz
// (the neighbours' shares into the owned columns, add_to_lanes).
template <class Kernels, bool RestVolumes>
void colour_pairs_column(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, float* gx, float* gy, float* gz, size_t begin,
                         size_t end, OwnedRange owned) {
    const KernelConstants& kc = params.kernel;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float* rho = fluid.density.data();
    const float m = fluid.mass, rest_volume = m / params.rest_density;
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t i0, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m), rest = hn::Set(d, rest_volume);
            V ax[G], ay[G], az[G], volume_i[G];
            for (int q = 0; q < G; ++q) {
                ax[q] = ay[q] = az[q] = hn::Zero(d);
                volume_i[q] = RestVolumes ? rest : hn::Set(d, m / rho[i0 + size_t(q)]);
            }
            auto terms = [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz,
                             const V*, const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                const V volume_j = RestVolumes ? rest : fluid_volumes(d, vm, rho, j);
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

// The boundary particles (walls, or the bodies' particles) of the x-column [begin, end) with
// their fluid neighbours, each pair once from the boundary's side: g_j += psi_b / rho0
// grad W_jb into gx, gy, gz (the fluid's columns beside it, owned; add_to_lanes). The walls
// and bodies are filled with colour, so that only the surface towards the air pulls.
template <class Kernels>
void colour_boundary_column(const NeighbourSets& sets, const FluidParams& params,
                            const FluidState& fluid, const BoundaryParticles& set, float* gx,
                            float* gy, float* gz, size_t begin, size_t end, OwnedRange owned) {
    const KernelConstants& kc = params.kernel;
    const float r2_min = 1e-12f * kc.h2, inv_rho0 = 1.0f / params.rest_density;
    const float *tx = set.x.data(), *ty = set.y.data(), *tz = set.z.data();
    for_each_cell_group(sets.grid, tx, ty, tz, begin, end, kMaxGroup, [&](size_t b, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V volume[G];
            for (int q = 0; q < G; ++q) volume[q] = hn::Set(d, set.psi[b + size_t(q)] * inv_rho0);
            for_each_pair_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                tx + b, ty + b, tz + b, r2_min,
                [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz, const V*,
                    const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                    // (dx, dy, dz) = x_b - x_j, so grad W_jb = -W'/r (dx, dy, dz).
                    V jx = hn::Zero(d), jy = jx, jz = jx;
                    M any = pair[0];
                    for (int q = 0; q < G; ++q) {
                        if (q > 0) any = hn::Or(any, pair[q]);
                        const V w = hn::IfThenElseZero(
                            pair[q], hn::Mul(volume[q], Kernels::grad_over_r(k, r[q], inv_r[q])));
                        jx = hn::NegMulAdd(w, dx[q], jx);
                        jy = hn::NegMulAdd(w, dy[q], jy);
                        jz = hn::NegMulAdd(w, dz[q], jz);
                    }
                    add_to_lanes(d, any, jx, gx, j, owned);
                    add_to_lanes(d, any, jy, gy, j, owned);
                    add_to_lanes(d, any, jz, gz, j, owned);
                });
        });
    });
}

// Calls visit(i, runs) for the band's particles band[begin, end), with their fluid runs.
template <class Visit>
HWY_INLINE void for_each_band_particle(const NeighbourSets& sets, const FluidState& fluid,
                                       const uint32_t* band, size_t begin, size_t end,
                                       Visit&& visit) {
    FluidRunsAround runs;
    for (size_t b = begin; b < end; ++b) {
        const size_t i = band[b];
        runs.update(sets, fluid.x[i], fluid.y[i], fluid.z[i]);
        visit(i, runs.fluid);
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
    for_each_band_group(sets, fluid, out.band.data(), begin, end, [&](size_t first, auto size) {
        constexpr int G = decltype(size)::value;
        float sums[G][4];  // the weights, then the weighted gradient
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V volume = hn::Set(d, fluid.mass / params.rest_density);
            V weights[G], sx[G], sy[G], sz[G];
            for (int q = 0; q < G; ++q) weights[q] = sx[q] = sy[q] = sz[q] = hn::Zero(d);
            for_each_near_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, x, y, z, x + first, y + first, z + first,
                [&](ptrdiff_t j, const M* near, const V*, const V*, const V*, const V* r2)
                    BUOY_LAMBDA_INLINE {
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
    const float *nx = s.nx.data(), *ny = s.ny.data(), *nz = s.nz.data();
    for_each_band_particle(
        sets, fluid, s.band.data(), begin, end, [&](size_t i, const NeighbourRuns& runs) {
            s.curvature[i] = 0.0f;
            if (nx[i] == 0.0f && ny[i] == 0.0f && nz[i] == 0.0f) return;  // no normal
            float divergence = 0.0f, moment = 0.0f;
            with_lanes_for(fluid.size(), [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V volume = hn::Set(d, fluid.mass / params.rest_density);
                const V vmin = hn::Set(d, r2_min);
                const V nxi = hn::Set(d, nx[i]), nyi = hn::Set(d, ny[i]), nzi = hn::Set(d, nz[i]);
                V div = hn::Zero(d), mom = div;
                for_each_near_vector_in(
                    d, k, runs, x, y, z, x[i], y[i], z[i],
                    [&](ptrdiff_t j, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                        const auto pair =
                            hn::And(hn::And(near, hn::Ge(r2, vmin)), with_normal(d, s, j));
                        if (hn::AllFalse(d, pair)) return;
                        const V safe_r2 = hn::Max(r2, vmin);
                        const V inv_r = reciprocal_sqrt(d, safe_r2);
                        const V v_grad = hn::IfThenElseZero(
                            pair, hn::Mul(volume,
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

// a_i -= 2 sigma <kappa>_i |g_i| n_i / rho0, with <kappa>_i the Shepard mean of the
// curvature over the fluid neighbours with a normal (i included), for the band's particles
// band[begin, end) with a normal.
template <class Kernels>
void csf_force_block(const NeighbourSets& sets, const FluidParams& params, const SurfaceNormals& s,
                     FluidState& fluid, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float two_sigma = 2.0f * params.surface_tension;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float inv_rho0 = 1.0f / params.rest_density;
    for_each_band_particle(
        sets, fluid, s.band.data(), begin, end, [&](size_t i, const NeighbourRuns& runs) {
            const float nxi = s.nx[i], nyi = s.ny[i], nzi = s.nz[i];
            if (nxi == 0.0f && nyi == 0.0f && nzi == 0.0f) return;  // no normal: no force
            float weights = 0.0f, sum = 0.0f;
            with_lanes_for(fluid.size(), [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V volume = hn::Set(d, fluid.mass * inv_rho0);
                V w_sum = hn::Zero(d), c_sum = w_sum;
                for_each_near_vector_in(
                    d, k, runs, x, y, z, x[i], y[i], z[i],
                    [&](ptrdiff_t j, auto near, V, V, V, V r2) BUOY_LAMBDA_INLINE {
                        const auto take = hn::And(near, with_normal(d, s, j));
                        const V w =
                            hn::IfThenElseZero(take, hn::Mul(volume, Kernels::density(k, r2)));
                        w_sum = hn::Add(w_sum, w);
                        c_sum = hn::MulAdd(w, hn::LoadU(d, s.curvature.data() + j), c_sum);
                    });
                weights = sum_lanes(d, w_sum), sum = sum_lanes(d, c_sum);
            });
            // grad c_i = -|grad c_i| n_i
            const float f = -two_sigma * (sum / weights) * s.colour_gradient[i] * inv_rho0;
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
            auto terms = [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz,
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

// Akinci et al. 2013, eq. 6 over m_j: the boundary particles (walls, or the bodies'
// particles) of the x-column [begin, end) with their fluid neighbours, each pair once from the
// boundary's side: a_j += -beta_b psi_b A(r) x_jb / r into ax, ay, az (the fluid's columns
// beside it, owned; add_to_lanes), beta_b the walls' or, with body_of, its body's.
template <class Kernels>
void adhesion_column(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                     const BoundaryParticles& set, const uint32_t* body_of,
                     const float* body_adhesion, float* ax, float* ay, float* az, size_t begin,
                     size_t end, OwnedRange owned) {
    const KernelConstants& kc = params.kernel;
    const AkinciKernels ak(kc.h);
    const float *tx = set.x.data(), *ty = set.y.data(), *tz = set.z.data();
    for_each_cell_group(sets.grid, tx, ty, tz, begin, end, kMaxGroup, [&](size_t b, auto size) {
        constexpr int G = decltype(size)::value;
        float pull[G];  // beta_b psi_b A's scale
        bool any_pull = false;
        for (int q = 0; q < G; ++q) {
            const size_t w = b + size_t(q);
            const float beta = body_of ? body_adhesion[body_of[w]] : params.adhesion;
            pull[q] = beta > 0.0f ? beta * set.psi[w] * ak.adhesion_scale : 0.0f;
            any_pull = any_pull || pull[q] != 0.0f;
        }
        if (!any_pull) return;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V four_over_h = hn::Set(d, 4.0f / kc.h), six = hn::Set(d, 6.0f);
            const V two_h = hn::Set(d, 2.0f * kc.h);
            V scale[G];
            for (int q = 0; q < G; ++q) scale[q] = hn::Set(d, pull[q]);
            for_each_pair_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                tx + b, ty + b, tz + b, 1e-12f * kc.h2,
                [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz, const V*,
                    const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                    // (dx, dy, dz) = x_b - x_j = -x_jb: the fluid is pulled towards b.
                    V jx = hn::Zero(d), jy = jx, jz = jx;
                    M any = hn::FirstN(d, 0);
                    for (int q = 0; q < G; ++q) {
                        // Eq. 7 beyond h / 2: (2/h)(2r - h)(h - r) = -4 r^2 / h + 6 r - 2 h,
                        // rounded perhaps just below 0 at either end.
                        const M take = hn::And(pair[q], hn::Gt(hn::Add(r[q], r[q]), k.h));
                        any = hn::Or(any, take);
                        const V base = hn::Max(hn::Sub(hn::NegMulAdd(hn::Mul(four_over_h, r[q]),
                                                                     r[q], hn::Mul(six, r[q])),
                                                       two_h),
                                               k.zero);
                        const V s = hn::IfThenElseZero(
                            take, hn::Mul(hn::Mul(scale[q], hn::Sqrt(hn::Sqrt(base))), inv_r[q]));
                        jx = hn::MulAdd(s, dx[q], jx);
                        jy = hn::MulAdd(s, dy[q], jy);
                        jz = hn::MulAdd(s, dz[q], jz);
                    }
                    if (hn::AllFalse(d, any)) return;
                    add_to_lanes(d, any, jx, ax, j, owned);
                    add_to_lanes(d, any, jy, ay, j, owned);
                    add_to_lanes(d, any, jz, az, j, owned);
                });
        });
    });
}

void ColourPairsColumn(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, bool rest_volumes, float* gx, float* gy, float* gz,
                       size_t begin, size_t end, OwnedRange owned) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        if (rest_volumes)
            colour_pairs_column<decltype(kernels), true>(sets, params, fluid, gx, gy, gz, begin,
                                                         end, owned);
        else
            colour_pairs_column<decltype(kernels), false>(sets, params, fluid, gx, gy, gz, begin,
                                                          end, owned);
    });
}

void ColourBoundaryColumn(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, bool bodies, float* gx, float* gy, float* gz,
                          size_t begin, size_t end, OwnedRange owned) {
    const BoundaryParticles& set = bodies ? sets.bodies->particles : sets.boundary;
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        colour_boundary_column<decltype(kernels)>(sets, params, fluid, set, gx, gy, gz, begin, end,
                                                  owned);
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

void AdhesionColumn(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                    bool bodies, const float* body_adhesion, float* ax, float* ay, float* az,
                    size_t begin, size_t end, OwnedRange owned) {
    const BoundaryParticles& set = bodies ? sets.bodies->particles : sets.boundary;
    const uint32_t* body_of = bodies ? sets.bodies->body.data() : nullptr;
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        adhesion_column<decltype(kernels)>(sets, params, fluid, set, body_of, body_adhesion, ax, ay,
                                           az, begin, end, owned);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(ColourPairsColumn);
HWY_EXPORT(ColourBoundaryColumn);
HWY_EXPORT(NormalsBlock);
HWY_EXPORT(CurvatureBlock);
HWY_EXPORT(CsfForceBlock);
HWY_EXPORT(AkinciPairsColumn);
HWY_EXPORT(AdhesionColumn);

namespace {

// Runs `fluid_pairs` and the walls' and bodies' pairs from their side in one schedule, three
// phases of x-columns for the boundary (a boundary column writes into the fluid's columns
// beside it). column(on_bodies, begin, end, near) runs one boundary column whose fluid columns
// `near` hold particles.
template <class Pairs, class BoundaryColumn>
void run_with_boundary_pairs(const NeighbourSets& sets, ColumnPass<Pairs> fluid_pairs, bool walls,
                             bool bodies, BoundaryColumn&& column) {
    auto boundary = [&](bool on_bodies, bool follows) {
        return column_pass(
            on_bodies ? *sets.body_cells : sets.boundary_cells, 3,
            [&, on_bodies](size_t begin, size_t end, long c) {
                const OwnedRange near = owned_columns(sets.grid, sets.fluid_cells, c - 1, c + 2);
                if (!near.empty()) column(on_bodies, begin, end, near);
            },
            follows);
    };
    for_each_column_with_boundary(sets.grid, walls, bodies, boundary, fluid_pairs);
}

}  // namespace

void simd_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                           const FluidState& fluid, bool csf, SurfaceNormals& out) {
    const size_t n = fluid.size();
    out.resize(n, false);
    float *gx = out.gx.data(), *gy = out.gy.data(), *gz = out.gz.data();
    // The walls' and bodies' shares sum apart, so that their passes run beside the fluid
    // pairs'.
    const Scratch scratch(sets, n, csf ? 3 : 0);
    float *bx = scratch[0], *by = scratch[1], *bz = scratch[2];
    fill_zero({gx, gy, gz, bx, by, bz}, n);
    // The fluid pairs once each, column by column in two phases; the walls' and bodies' pairs
    // from their side; then per particle the sum and its length.
    auto fluid_pairs = column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
        BUOY_DISPATCH(ColourPairsColumn, params.simd)
        (sets, params, fluid, csf, gx, gy, gz, begin, end,
         owned_columns(sets.grid, sets.fluid_cells, c, c + 2));
    });
    run_with_boundary_pairs(sets, fluid_pairs, csf && sets.boundary.size() > 0,
                            csf && sets.has_bodies(),
                            [&](bool bodies, size_t begin, size_t end, OwnedRange near) {
                                BUOY_DISPATCH(ColourBoundaryColumn, params.simd)
                                (sets, params, fluid, bodies, bx, by, bz, begin, end, near);
                            });
    float* length = out.colour_gradient.data();
    for_each_particle_block(n, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            if (csf) gx[i] += bx[i], gy[i] += by[i], gz[i] += bz[i];
            length[i] = std::sqrt(gx[i] * gx[i] + gy[i] * gy[i] + gz[i] * gz[i]);
        }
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
    const size_t n = fluid.size();
    const bool pairs = params.surface_tension > 0.0f;  // gamma scales them all
    const bool walls = params.adhesion > 0.0f && sets.boundary.size() > 0;
    const bool bodies = sets.has_bodies() && std::any_of(body_adhesion.begin(), body_adhesion.end(),
                                                         [](float b) { return b > 0; });
    if (!pairs && !walls && !bodies) return;
    // The fluid pairs' terms and the boundary's sum apart, so that their passes run side by
    // side.
    const Scratch scratch(sets, n, 6);
    float *ax = scratch[0], *ay = scratch[1], *az = scratch[2];
    float *bx = scratch[3], *by = scratch[4], *bz = scratch[5];
    fill_zero({ax, ay, az, bx, by, bz}, n);
    // The fluid pairs once each, column by column in two phases; the walls' and bodies'
    // adhesion from their side; then per particle the sum into the accelerations.
    auto fluid_pairs = column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
        if (!pairs) return;
        BUOY_DISPATCH(AkinciPairsColumn, params.simd)
        (sets, params, colour, fluid, ax, ay, az, begin, end,
         owned_columns(sets.grid, sets.fluid_cells, c, c + 2));
    });
    run_with_boundary_pairs(sets, fluid_pairs, walls, bodies,
                            [&](bool on_bodies, size_t begin, size_t end, OwnedRange near) {
                                BUOY_DISPATCH(AdhesionColumn, params.simd)
                                (sets, params, fluid, on_bodies, body_adhesion.data(), bx, by, bz,
                                 begin, end, near);
                            });
    for_each_particle_block(n, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            fluid.ax[i] += ax[i] + bx[i], fluid.ay[i] += ay[i] + by[i];
            fluid.az[i] += az[i] + bz[i];
        }
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
