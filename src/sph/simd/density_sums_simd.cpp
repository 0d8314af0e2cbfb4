// SIMD density sums of WCSPH (and of DFSPH's density), compiled once per Highway target
// (foreach_target.h re-includes this file) and dispatched at run time to the best one the
// CPU has. The formulas, and the papers they come from, are those of the scalar reference in
// sph/wcsph_stages.cpp; here each instruction handles Lanes(d) candidate neighbours of one
// particle at once. The candidates of a particle are the 9 contiguous index runs of the
// cell-sorted arrays around it (grid.hpp), so every load is a plain contiguous load, no
// gather (sph/simd/simd_kernels-inl.h). The force sums are in force_sums_simd.cpp: apart,
// the two compile side by side.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/density_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "sph/equation_of_state.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/scratch_arrays.hpp"
#include "sph/simd/simd_dispatch.hpp"
#include "sph/simd/simd_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Adds sum_j W(x_qj) (weight null) or sum_j w_j W(x_qj) over the set's particles within h
// of each particle q of a group of G at (px[q], py[q], pz[q]) to sum[q], and how many there
// were to count[q].
template <class Kernels, int G>
HWY_INLINE void add_density_over_set(const GridGeometry& g, const CellRanges& cells, const float* x,
                                     const float* y, const float* z, const float* weight,
                                     size_t set_size, const KernelConstants& kc, const float* px,
                                     const float* py, const float* pz, float* sum, size_t* count) {
    with_lanes_for(set_size, [&](auto d) {
        using V = hn::Vec<decltype(d)>;
        using M = hn::Mask<decltype(d)>;
        const KernelVectors<decltype(d)> k(d, kc);
        V acc[G];
        size_t found[G];
        for (int q = 0; q < G; ++q) acc[q] = hn::Zero(d), found[q] = 0;
        for_each_near_vector_of_group<G>(
            d, k, g, cells, x, y, z, px, py, pz,
            [&](ptrdiff_t j, const M* near, const V*, const V*, const V*, const V* r2)
                BUOY_LAMBDA_INLINE {
                    const V wj = weight ? hn::LoadU(d, weight + j) : k.one;
                    for (int q = 0; q < G; ++q) {
                        V w = Kernels::density(k, r2[q]);
                        if (weight) w = hn::Mul(w, wj);
                        acc[q] = hn::Add(acc[q], hn::IfThenElseZero(near[q], w));
                        found[q] += hn::CountTrue(d, near[q]);
                    }
                });
        for (int q = 0; q < G; ++q) {
            sum[q] += hn::GetLane(hn::SumOfLanes(d, acc[q]));
            count[q] += found[q];
        }
    });
}

// One candidate vector of a density sum that serves both sides of each pair: W within h into
// the group's own sums acc[q] and counts found[q], and, into the candidates' sum and count at
// sum + j and count + j, the group's W (each times weight[q] when there are weights: a
// boundary particle's psi) and how many group particles reached them (owned: add_to_lanes).
template <class Kernels, int G, class D>
HWY_INLINE void add_density_both_ways(D d, const KernelVectors<D>& k, const hn::Mask<D>* near,
                                      const hn::Vec<D>* r2, const hn::Vec<D>* weight,
                                      hn::Vec<D>* acc, size_t* found, float* sum, float* count,
                                      ptrdiff_t j, const OwnedRange& owned) {
    using V = hn::Vec<D>;
    using M = hn::Mask<D>;
    V wj = hn::Zero(d), cj = hn::Zero(d);
    M any = near[0];
    for (int q = 0; q < G; ++q) {
        const V w = hn::IfThenElseZero(near[q], Kernels::density(k, r2[q]));
        acc[q] = hn::Add(acc[q], w);
        found[q] += hn::CountTrue(d, near[q]);
        wj = weight ? hn::MulAdd(weight[q], w, wj) : hn::Add(wj, w);
        cj = hn::Add(cj, hn::IfThenElseZero(near[q], k.one));
        if (q > 0) any = hn::Or(any, near[q]);
    }
    add_to_lanes(d, any, wj, sum, j, owned);
    add_to_lanes(d, any, cj, count, j, owned);
}

// The fluid pairs of the x-column [begin, end), each once (Newton's third law: W_ij = W_ji):
// sum[i] += W_ij and count[i] += 1 for both particles of every pair within h.
// With Continuity (sets.continuity) also the fluid pairs' terms of the continuity density's
// rate, into sets.continuity.rate: its velocity term is the same for i and j, its diffusive
// term opposite but for the volumes m / rho_j and m / rho_i.
// With `log`, the column's candidate vectors are recorded there (PairVisitLog).
template <class Kernels, bool Continuity>
void pair_density_column(const NeighbourSets& sets, const FluidParams& params,
                         const FluidState& fluid, float* sum, float* count, size_t begin,
                         size_t end, OwnedRange owned, PairVisitLog::Column* log) {
    const KernelConstants& kc = params.kernel;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    const float* carried = sets.continuity.density;
    float* rate = sets.continuity.rate;
    const float m = fluid.mass;
    const glm::vec3 hydrostatic = params.diffusion_hydrostatic * params.gravity;
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t i0, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V acc[G];
            size_t found[G];
            for (int q = 0; q < G; ++q) acc[q] = hn::Zero(d), found[q] = 0;
            // The rate's sums and constants (unused without Continuity).
            V rate_acc[G], vxi[G], vyi[G], vzi[G], rhoi[G], volume_i[G];
            const V vm = hn::Set(d, m);
            const V two_diffusion = hn::Set(d, 2.0f * params.diffusion);
            const V hydro_x = hn::Set(d, hydrostatic.x), hydro_y = hn::Set(d, hydrostatic.y);
            const V hydro_z = hn::Set(d, hydrostatic.z);
            if constexpr (Continuity)
                for (int q = 0; q < G; ++q) {
                    const size_t i = i0 + size_t(q);
                    rate_acc[q] = hn::Zero(d);
                    vxi[q] = hn::Set(d, vx[i]), vyi[q] = hn::Set(d, vy[i]);
                    vzi[q] = hn::Set(d, vz[i]);
                    // (Without a carried density, Morris & Monaghan's switch's rate: the
                    // velocity terms alone.)
                    rhoi[q] = hn::Set(d, carried ? carried[i] : 0.0f);
                    volume_i[q] = hn::Set(d, carried ? m / carried[i] : 0.0f);
                }
            // The rate's terms of one candidate vector's pairs (pair_visit: no coincident ones).
            auto rate_terms = [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz,
                                  const V*, const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                const V vxj = hn::LoadU(d, vx + j), vyj = hn::LoadU(d, vy + j);
                const V vzj = hn::LoadU(d, vz + j);
                const V rhoj = carried ? hn::LoadU(d, carried + j) : hn::Zero(d);
                const V volume_j = carried ? hn::Mul(vm, reciprocal(d, rhoj)) : hn::Zero(d);
                V rate_j = hn::Zero(d);
                M any = pair[0];
                for (int q = 0; q < G; ++q) {
                    if (q > 0) any = hn::Or(any, pair[q]);
                    const V g =
                        hn::IfThenElseZero(pair[q], Kernels::grad_over_r(k, r[q], inv_r[q]));
                    const V approach = hn::MulAdd(hn::Sub(vxi[q], vxj), dx[q],
                                                  hn::MulAdd(hn::Sub(vyi[q], vyj), dy[q],
                                                             hn::Mul(hn::Sub(vzi[q], vzj), dz[q])));
                    const V velocity = hn::Mul(vm, approach);
                    if (!carried) {
                        rate_acc[q] = hn::MulAdd(g, velocity, rate_acc[q]);
                        rate_j = hn::MulAdd(g, velocity, rate_j);
                        continue;
                    }
                    const V hydro = hn::MulAdd(hydro_x, dx[q],
                                               hn::MulAdd(hydro_y, dy[q], hn::Mul(hydro_z, dz[q])));
                    const V diffusion =
                        hn::Mul(two_diffusion, hn::Sub(hn::Sub(rhoi[q], rhoj), hydro));
                    rate_acc[q] =
                        hn::MulAdd(g, hn::MulAdd(diffusion, volume_j, velocity), rate_acc[q]);
                    rate_j = hn::MulAdd(g, hn::NegMulAdd(diffusion, volume_i[q], velocity), rate_j);
                }
                add_to_lanes(d, any, rate_j, rate, j, owned);
            };
            auto rate_pairs = pair_visit<G>(d, 1e-12f * kc.h2, rate_terms);
            for_each_forward_near_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, x, y, z, i0,
                [&](ptrdiff_t j, const M* near, const V* dx, const V* dy, const V* dz, const V* r2)
                    BUOY_LAMBDA_INLINE {
                        add_density_both_ways<Kernels, G>(d, k, near, r2, nullptr, acc, found, sum,
                                                          count, j, owned);
                        if constexpr (Continuity) rate_pairs(j, near, dx, dy, dz, r2);
                    },
                log);
            for (int q = 0; q < G; ++q) {
                sum[i0 + q] += hn::GetLane(hn::SumOfLanes(d, acc[q]));
                count[i0 + q] += float(found[q]);
                if constexpr (Continuity)
                    rate[i0 + q] += hn::GetLane(hn::SumOfLanes(d, rate_acc[q]));
            }
        });
    });
}

void PairDensityColumn(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* sum, float* count, size_t begin, size_t end,
                       OwnedRange owned, PairVisitLog::Column* log) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        using Kernels = decltype(kernels);
        if (sets.continuity.on())
            pair_density_column<Kernels, true>(sets, params, fluid, sum, count, begin, end, owned,
                                               log);
        else
            pair_density_column<Kernels, false>(sets, params, fluid, sum, count, begin, end, owned,
                                                log);
    });
}

// Finishes the density of the boundary particles [b, b + G) of target from their fluid sums:
// rho_b = m fluid_sum + the walls' share (wall_share, or summed) + the bodies' share, or rho0
// where no fluid is in reach (zero pressure; no fluid feels it).
template <class Kernels, int G>
HWY_INLINE void finish_boundary_density(const NeighbourSets& sets, const FluidParams& params,
                                        const FluidState& fluid, BoundaryParticles& target,
                                        const float* wall_share, size_t b, const float* fluid_sum,
                                        const size_t* reached) {
    const KernelConstants& k = params.kernel;
    const BoundaryParticles& walls = sets.boundary;
    const BoundaryParticles* body = sets.has_bodies() ? &sets.bodies->particles : nullptr;
    const float *tx = target.x.data() + b, *ty = target.y.data() + b, *tz = target.z.data() + b;
    float boundary_sum[G] = {};
    size_t any_reached = 0, unused[G] = {};
    for (int q = 0; q < G; ++q) any_reached += reached[q];
    if (any_reached > 0) {
        if (wall_share)
            for (int q = 0; q < G; ++q) boundary_sum[q] = wall_share[b + q];
        else
            add_density_over_set<Kernels, G>(sets.grid, sets.boundary_cells, walls.x.data(),
                                             walls.y.data(), walls.z.data(), walls.psi.data(),
                                             walls.size(), k, tx, ty, tz, boundary_sum, unused);
        if (body)
            add_density_over_set<Kernels, G>(sets.grid, *sets.body_cells, body->x.data(),
                                             body->y.data(), body->z.data(), body->psi.data(),
                                             body->size(), k, tx, ty, tz, boundary_sum, unused);
    }
    for (int q = 0; q < G; ++q)
        target.density[b + q] =
            reached[q] == 0 ? params.rest_density : fluid.mass * fluid_sum[q] + boundary_sum[q];
}

// rho_i = m (W(0) + pair_sum_i) + the walls' and bodies' shares, and the neighbour count,
// for the particles [begin, end); fluid.density holds pair_sum_i on entry. With wall_sum the
// walls' shares and neighbours are in wall_sum and wall_count already (the wall pass), and
// with bodies_done the bodies' too (the bodies' pass).
template <class Kernels>
void density_block(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                   const float* pair_count, const float* wall_sum, const float* wall_count,
                   bool bodies_done, size_t begin, size_t end) {
    const KernelConstants& k = params.kernel;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const BoundaryParticles& walls = sets.boundary;
    const BoundaryParticles* body =
        sets.has_bodies() && !bodies_done ? &sets.bodies->particles : nullptr;
    const hn::CappedTag<float, 1> d1;
    const float self = hn::GetLane(Kernels::density(KernelVectors(d1, k), hn::Zero(d1)));
    if (wall_sum && !body) {  // nothing left to walk: one particle at a time, no groups
        for (size_t p = begin; p < end; ++p) {
            fluid.density[p] = fluid.mass * (self + fluid.density[p]) + wall_sum[p];
            fluid.neighbours[p] =
                uint16_t(std::min<size_t>(size_t(pair_count[p] + wall_count[p]), 65535));
        }
        return;
    }
    for_each_cell_group(sets.grid, x, y, z, begin, end, kMaxGroup, [&](size_t i, auto size) {
        constexpr int G = decltype(size)::value;
        float boundary_sum[G] = {};
        size_t count[G] = {};
        if (wall_sum)
            for (int q = 0; q < G; ++q)
                boundary_sum[q] = wall_sum[i + size_t(q)],
                count[q] = size_t(wall_count[i + size_t(q)]);
        else
            add_density_over_set<Kernels, G>(
                sets.grid, sets.boundary_cells, walls.x.data(), walls.y.data(), walls.z.data(),
                walls.psi.data(), walls.size(), k, x + i, y + i, z + i, boundary_sum, count);
        if (body)
            add_density_over_set<Kernels, G>(
                sets.grid, *sets.body_cells, body->x.data(), body->y.data(), body->z.data(),
                body->psi.data(), body->size(), k, x + i, y + i, z + i, boundary_sum, count);
        for (int q = 0; q < G; ++q) {
            const size_t p = i + size_t(q);
            fluid.density[p] = fluid.mass * (self + fluid.density[p]) + boundary_sum[q];
            fluid.neighbours[p] =
                uint16_t(std::min<size_t>(size_t(pair_count[p]) + count[q], 65535));
        }
    });
}

void DensityBlock(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                  const float* pair_count, const float* wall_sum, const float* wall_count,
                  bool bodies_done, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        density_block<decltype(kernels)>(sets, params, fluid, pair_count, wall_sum, wall_count,
                                         bodies_done, begin, end);
    });
}

// The walls (or the bodies' particles, wall_share null) of the x-column [begin, end) with
// their fluid neighbours, each fluid-boundary pair once for both: the boundary particle's
// density (as sum_boundary_density in wcsph_stages.cpp), and the fluid's share of it,
// wall_sum_j += psi_b W_bj
// and count_j += 1. With `wall_rate`, also the boundary's terms of the continuity density's
// rate, wall_rate_j += psi_b (u_j - u_b) . grad W_jb, u_b from (ux, uy, uz) (null: at rest).
template <class Kernels>
void boundary_density_column(const NeighbourSets& sets, const FluidParams& params,
                             const FluidState& fluid, BoundaryParticles& walls,
                             const float* wall_share, float* wall_sum, float* count, size_t begin,
                             size_t end, OwnedRange owned, const float* ux, const float* uy,
                             const float* uz, float* wall_rate) {
    const KernelConstants& kc = params.kernel;
    const float *tx = walls.x.data(), *ty = walls.y.data(), *tz = walls.z.data();
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    for_each_cell_group(sets.grid, tx, ty, tz, begin, end, kMaxGroup, [&](size_t b, auto size) {
        constexpr int G = decltype(size)::value;
        float fluid_sum[G] = {};
        size_t reached[G] = {};
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V acc[G], psi[G], ubx[G], uby[G], ubz[G];
            for (int q = 0; q < G; ++q) {
                const size_t w = b + size_t(q);
                acc[q] = hn::Zero(d), psi[q] = hn::Set(d, walls.psi[w]);
                ubx[q] = hn::Set(d, ux ? ux[w] : 0.0f), uby[q] = hn::Set(d, uy ? uy[w] : 0.0f);
                ubz[q] = hn::Set(d, uz ? uz[w] : 0.0f);
            }
            // The rate's terms of one candidate vector's pairs (pair_visit: no coincident ones).
            // (dx, dy, dz) = x_b - x_j: psi_b W'/r (u_j - u_b) . (x_j - x_b).
            auto rate_terms = [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz,
                                  const V*, const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                const V vxj = hn::LoadU(d, vx + j), vyj = hn::LoadU(d, vy + j);
                const V vzj = hn::LoadU(d, vz + j);
                V rate_j = hn::Zero(d);
                M any = pair[0];
                for (int q = 0; q < G; ++q) {
                    if (q > 0) any = hn::Or(any, pair[q]);
                    const V w = hn::IfThenElseZero(
                        pair[q], hn::Mul(psi[q], Kernels::grad_over_r(k, r[q], inv_r[q])));
                    const V u = hn::MulAdd(hn::Sub(vxj, ubx[q]), dx[q],
                                           hn::MulAdd(hn::Sub(vyj, uby[q]), dy[q],
                                                      hn::Mul(hn::Sub(vzj, ubz[q]), dz[q])));
                    rate_j = hn::NegMulAdd(w, u, rate_j);
                }
                add_to_lanes(d, any, rate_j, wall_rate, j, owned);
            };
            auto rate_pairs = pair_visit<G>(d, 1e-12f * kc.h2, rate_terms);
            for_each_near_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                tx + b, ty + b, tz + b,
                [&](ptrdiff_t j, const M* near, const V* dx, const V* dy, const V* dz, const V* r2)
                    BUOY_LAMBDA_INLINE {
                        add_density_both_ways<Kernels, G>(d, k, near, r2, psi, acc, reached,
                                                          wall_sum, count, j, owned);
                        if (wall_rate) rate_pairs(j, near, dx, dy, dz, r2);
                    });
            for (int q = 0; q < G; ++q) fluid_sum[q] = hn::GetLane(hn::SumOfLanes(d, acc[q]));
        });
        finish_boundary_density<Kernels, G>(sets, params, fluid, walls, wall_share, b, fluid_sum,
                                            reached);
    });
}

void BoundaryDensityColumn(const NeighbourSets& sets, const FluidParams& params,
                           const FluidState& fluid, BoundaryParticles& walls,
                           const float* wall_share, float* wall_sum, float* count, size_t begin,
                           size_t end, OwnedRange owned, const float* ux, const float* uy,
                           const float* uz, float* wall_rate) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        boundary_density_column<decltype(kernels)>(sets, params, fluid, walls, wall_share, wall_sum,
                                                   count, begin, end, owned, ux, uy, uz, wall_rate);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(PairDensityColumn);
HWY_EXPORT(DensityBlock);
HWY_EXPORT(BoundaryDensityColumn);

// The fluid pairs once each, column by column in two phases (their shares go to both
// particles); with walls, then the walls with their fluid neighbours in three phases (each
// fluid-wall pair once, for the wall's density and the fluid's); with walls and bodies, the
// bodies' particles likewise; then, per particle, what is left (the walls' and bodies' shares
// not summed yet) and the sum.
void simd_sum_density(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                      BoundaryParticles* walls, const float* wall_share, BoundaryParticles* bodies,
                      bool pressures, DensityStats* stats) {
    const size_t n = fluid.size();
    // The continuity density's rate: the fluid pairs' terms into it, the walls' and bodies'
    // into an array of their own (as their densities' shares), added at the end.
    const ContinuityRate& continuity = sets.continuity;
    const bool bodies_done = walls && bodies && sets.has_bodies();
    if (continuity.on() && !(walls && (bodies_done || !sets.has_bodies())))
        throw std::logic_error(
            "simd_sum_density: the continuity density's rate needs the walls and bodies in the "
            "pass");
    const Scratch scratch(sets, n, continuity.on() ? 4 : walls ? 3 : 1);
    float* pair_sum = fluid.density.data();
    float* pair_count = scratch[0];
    // The walls and bodies sum into arrays of their own, so that their pass runs beside the
    // fluid pairs' (the counts are whole numbers: their sum is exact in any order).
    float* wall_sum = walls ? scratch[1] : nullptr;
    float* wall_count = walls ? scratch[2] : nullptr;
    float* wall_rate = continuity.on() ? scratch[3] : nullptr;
    fill_zero({pair_sum, pair_count, wall_sum, wall_count, continuity.rate, wall_rate}, n);
    // The force pass of the same step replays the fluid pairs' walk from the log.
    PairVisitLog* log = sets.visit_log;
    if (log) {
        log->valid = false;
        log->columns.resize(size_t(sets.grid.nx));
        for (PairVisitLog::Column& column : log->columns) column.used = 0;
    }
    auto fluid_pairs = column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
        BUOY_DISPATCH(PairDensityColumn, params.simd)
        (sets, params, fluid, pair_sum, pair_count, begin, end,
         owned_columns(sets.grid, sets.fluid_cells, c, c + 2),
         log ? &log->columns[size_t(c)] : nullptr);
    });
    // A boundary particle's fluid neighbours lie in its x-column or the two beside it. Without
    // any there (most of a tank at first), its density is rest density.
    auto boundary_pass = [&](const CellRanges& cells, BoundaryParticles& particles,
                             const float* own_share, bool follows) {
        BoundaryParticles* set = &particles;
        // The bodies' particles move with their bodies' surfaces; the walls are at rest.
        const BodyBoundary* moving = set == walls ? nullptr : sets.bodies;
        return column_pass(
            cells, 3,
            [&, set, own_share, moving](size_t begin, size_t end, long c) {
                // The fluid columns beside it: where its shares go, and no other column's.
                const OwnedRange fluid_near =
                    owned_columns(sets.grid, sets.fluid_cells, c - 1, c + 2);
                if (fluid_near.empty()) {
                    std::fill(set->density.begin() + long(begin), set->density.begin() + long(end),
                              params.rest_density);
                } else {
                    BUOY_DISPATCH(BoundaryDensityColumn, params.simd)
                    (sets, params, fluid, *set, own_share, wall_sum, wall_count, begin, end,
                     fluid_near, moving ? moving->vx.data() : nullptr,
                     moving ? moving->vy.data() : nullptr, moving ? moving->vz.data() : nullptr,
                     wall_rate);
                }
                if (pressures)
                    pressures_from_densities(params, set->density.data(), set->pressure.data(),
                                             begin, end);
            },
            follows);
    };
    // The bodies' particles (their walls' share is summed: they move) add into the walls'
    // sums after the walls, so that each fluid particle adds its shares in an order fixed by
    // the grid.
    if (bodies_done)
        for_each_column_of_passes(sets.grid, fluid_pairs,
                                  boundary_pass(sets.boundary_cells, *walls, wall_share, false),
                                  boundary_pass(*sets.body_cells, *bodies, nullptr, true));
    else if (walls)
        for_each_column_of_passes(sets.grid, fluid_pairs,
                                  boundary_pass(sets.boundary_cells, *walls, wall_share, false));
    else
        for_each_column_of_passes(sets.grid, fluid_pairs);
    if (log) {
        log->valid = true;
        log->target = params.simd.target;
        log->particles = n;
        log->positions = fluid.x.data();
    }
    // density_stats's blocks are these.
    static_assert(kStatsBlock == kSimdBlock);
    thread_local std::vector<DensityTally> tallies;  // the caller's, grown once
    tallies.resize(stats ? (n + kSimdBlock - 1) / kSimdBlock : 0);
    DensityTally* tally = stats ? tallies.data() : nullptr;
    for_each_particle_block(n, [&](size_t begin, size_t end) {
        BUOY_DISPATCH(DensityBlock, params.simd)
        (sets, params, fluid, pair_count, wall_sum, wall_count, bodies_done, begin, end);
        if (pressures)
            pressures_from_densities(params, fluid.density.data(), fluid.pressure.data(), begin,
                                     end);
        if (wall_rate)
            for (size_t p = begin; p < end; ++p) continuity.rate[p] += wall_rate[p];
        if (tally) tally[begin / kSimdBlock] = tally_density(params, fluid, begin, end);
    });
    if (stats) *stats = density_stats_of(tally, tallies.size(), n);
}

}  // namespace buoy
#endif  // HWY_ONCE
