// SIMD versions of the DFSPH neighbour passes of sph/dfsph_stages.cpp (the scalar reference
// and its sources): the gathering of the step's pairs with the factor alpha (over the grid's
// candidate vectors), then the density rate and the pressure impulses over those pairs (a
// gather of the neighbours' v or kappa per vector of pairs). Compiled once per Highway
// target and dispatched at run time like the WCSPH sums.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/dfsph_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "sph/dfsph_stages.hpp"
#include "sph/simd/dfsph_sums_simd.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
HWY_INLINE float sum_lanes(D d, hn::Vec<D> v) {
    return hn::GetLane(hn::SumOfLanes(d, v));
}

// One boundary set (the walls, or the bodies' particles with their surface velocities).
struct SetRef {
    const CellRanges* cells;
    const float *x, *y, *z, *psi, *ux, *uy, *uz;  // ux etc. null for the walls
    size_t size;
    bool store;  // the pairs are kept (the pressure walls)
};

// Calls f(set) for the walls (their pairs kept when store_walls), then the bodies.
template <class F>
HWY_INLINE void for_each_boundary_set(const NeighbourSets& sets, bool store_walls, F&& f) {
    const BoundaryParticles& w = sets.boundary;
    f(SetRef{&sets.boundary_cells, w.x.data(), w.y.data(), w.z.data(), w.psi.data(), nullptr,
             nullptr, nullptr, w.size(), store_walls});
    if (sets.has_bodies()) {
        const BodyBoundary& b = *sets.bodies;
        const BoundaryParticles& q = b.particles;
        f(SetRef{sets.body_cells, q.x.data(), q.y.data(), q.z.data(), q.psi.data(), b.vx.data(),
                 b.vy.data(), b.vz.data(), q.size(), false});
    }
}

// How many candidates the grid's runs around p hold (a bound on the pairs found there).
HWY_INLINE size_t candidate_count(const GridGeometry& g, const CellRanges& cells, float px,
                                  float py, float pz) {
    size_t candidates = 0;
    const NeighbourRuns runs = neighbour_runs(g, cells, px, py, pz);
    for (int r = 0; r < runs.count; ++r) candidates += runs.end[r] - runs.begin[r];
    return candidates;
}

// One candidate vector's gradients: weight grad W(p - x_j) in the lanes of `near` not closer
// than r2_min (`pair`; no direction closer), zero elsewhere.
template <class Kernels, class D, class M, class V = hn::Vec<D>>
struct PairGradient {
    M pair;
    V gx, gy, gz;
    HWY_INLINE PairGradient(D d, const KernelVectors<D>& k, M near, V vmin, V weight, V dx, V dy,
                            V dz, V r2)
        : pair(hn::And(near, hn::Ge(r2, vmin))) {
        const V safe_r2 = hn::Max(r2, vmin);
        const V inv_r = reciprocal_sqrt(d, safe_r2);
        const V grad = hn::IfThenElseZero(
            pair, hn::Mul(weight, Kernels::grad_over_r(k, hn::Mul(safe_r2, inv_r), inv_r)));
        gx = hn::Mul(grad, dx), gy = hn::Mul(grad, dy), gz = hn::Mul(grad, dz);
    }
};

// Appends the pair lanes (indices j, j + 1, ... and gradients) to the block's arrays, in lane
// order; the block has room for a full vector (PairGradients::Block::make_room).
template <class D, class P>
HWY_INLINE void append_pairs(D d, PairGradients::Block& block, size_t j, const P& g) {
    const hn::RebindToSigned<D> di;
    const size_t used = block.used;
    hn::CompressStore(hn::Iota(di, int32_t(j)), hn::RebindMask(di, g.pair), di,
                      block.j.data() + used);
    hn::CompressStore(g.gx, g.pair, d, block.gx.data() + used);
    hn::CompressStore(g.gy, g.pair, d, block.gy.data() + used);
    block.used += hn::CompressStore(g.gz, g.pair, d, block.gz.data() + used);
}

// Writes the pairs of the particles [begin, end), one block, with their density (as
// DensityBlock of sph/simd/neighbour_sums_simd.cpp), neighbour count and alpha: the lanes of
// each candidate vector that hold a pair are compressed into the block's arrays, in lane
// order, so the list is the scalar gathering's.
template <class Kernels>
void gather_block(const NeighbourSets& sets, const FluidParams& params, bool wall_pairs,
                  FluidState& fluid, PairGradients& pairs, float* alpha, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float m = fluid.mass, r2_min = 1e-12f * kc.h2;
    PairGradients::Block& block = pairs.blocks[begin / kSimdBlock];
    block.used = 0;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    for (size_t i = begin; i < end; ++i) {
        const float px = x[i], py = y[i], pz = z[i];
        size_t candidates = candidate_count(sets.grid, sets.fluid_cells, px, py, pz);
        if (wall_pairs) candidates += candidate_count(sets.grid, sets.boundary_cells, px, py, pz);
        block.make_room(candidates);  // kSlack covers a vector's overhang
        pairs.first[i] = uint32_t(block.used);
        float g[3] = {0, 0, 0}, squares = 0.0f, fluid_sum = 0.0f, boundary_sum = 0.0f;
        size_t count = 0;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m), vmin = hn::Set(d, r2_min);
            V sx = hn::Zero(d), sy = sx, sz = sx, sq = sx, rho = sx;
            for_each_near_vector(
                d, k, sets.grid, sets.fluid_cells, x, y, z, px, py, pz,
                [&](size_t j, auto near, V dx, V dy, V dz, V r2) {
                    rho = hn::Add(rho, hn::IfThenElseZero(near, Kernels::density(k, r2)));
                    count += hn::CountTrue(d, near);
                    const PairGradient<Kernels, decltype(d), decltype(near)> g(d, k, near, vmin, vm,
                                                                               dx, dy, dz, r2);
                    sx = hn::Add(sx, g.gx), sy = hn::Add(sy, g.gy), sz = hn::Add(sz, g.gz);
                    sq = hn::MulAdd(g.gx, g.gx, hn::MulAdd(g.gy, g.gy, hn::MulAdd(g.gz, g.gz, sq)));
                    append_pairs(d, block, j, g);
                });
            g[0] += sum_lanes(d, sx), g[1] += sum_lanes(d, sy), g[2] += sum_lanes(d, sz);
            squares += sum_lanes(d, sq);
            fluid_sum += sum_lanes(d, rho);
        });
        pairs.split[i] = uint32_t(block.used);
        // The walls and bodies: density, gradient sum and its flux of the bodies' velocities;
        // with pressure walls, the walls' pairs too.
        float w[3] = {0, 0, 0}, flux = 0.0f;
        for_each_boundary_set(sets, wall_pairs, [&](const SetRef& set) {
            with_lanes_for(set.size, [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V vmin = hn::Set(d, r2_min);
                V sx = hn::Zero(d), sy = sx, sz = sx, sf = sx, rho = sx;
                for_each_near_vector(
                    d, k, sets.grid, *set.cells, set.x, set.y, set.z, px, py, pz,
                    [&](size_t j, auto near, V dx, V dy, V dz, V r2) {
                        const V psi = hn::LoadU(d, set.psi + j);
                        rho = hn::Add(
                            rho, hn::IfThenElseZero(near, hn::Mul(Kernels::density(k, r2), psi)));
                        count += hn::CountTrue(d, near);
                        const PairGradient<Kernels, decltype(d), decltype(near)> g(
                            d, k, near, vmin, psi, dx, dy, dz, r2);
                        sx = hn::Add(sx, g.gx), sy = hn::Add(sy, g.gy), sz = hn::Add(sz, g.gz);
                        if (set.ux) {
                            sf = hn::MulAdd(hn::LoadU(d, set.ux + j), g.gx, sf);
                            sf = hn::MulAdd(hn::LoadU(d, set.uy + j), g.gy, sf);
                            sf = hn::MulAdd(hn::LoadU(d, set.uz + j), g.gz, sf);
                        }
                        if (set.store) append_pairs(d, block, j, g);
                    });
                w[0] += sum_lanes(d, sx), w[1] += sum_lanes(d, sy), w[2] += sum_lanes(d, sz);
                flux += sum_lanes(d, sf);
                boundary_sum += sum_lanes(d, rho);
            });
        });
        pairs.last[i] = uint32_t(block.used);
        fluid.density[i] = m * fluid_sum + boundary_sum;
        fluid.neighbours[i] = uint16_t(std::min<size_t>(count - 1, 65535));  // self excluded
        pairs.wall_x[i] = w[0], pairs.wall_y[i] = w[1], pairs.wall_z[i] = w[2];
        pairs.wall_flux[i] = flux;
        g[0] += w[0], g[1] += w[1], g[2] += w[2];
        const float denominator = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + squares;
        alpha[i] = denominator > 0.0f ? 1.0f / denominator : 0.0f;
    }
}

// Calls visit(idx, gx, gy, gz) for the vectors of particle i's pairs [first, last) of its
// block: the neighbours' indices and m grad W_ij, lanes past `last` zero (index 0, gradient
// 0, so that they add nothing).
template <class D, class Visit>
HWY_INLINE void for_each_pair_of(D d, const PairGradients& pairs, size_t i, size_t first,
                                 size_t last, Visit&& visit) {
    const hn::RebindToSigned<D> di;
    const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
    const size_t n = hn::Lanes(d);
    for (size_t p = first; p < last; p += n) {
        // Full loads (the block's slack keeps them inside its arrays), lanes past the end
        // zeroed: Highway 1.0's MaskedLoad wants aligned addresses.
        const auto lanes = hn::FirstN(d, last - p);
        visit(hn::IfThenElseZero(hn::RebindMask(di, lanes), hn::LoadU(di, b.j.data() + p)),
              hn::IfThenElseZero(lanes, hn::LoadU(d, b.gx.data() + p)),
              hn::IfThenElseZero(lanes, hn::LoadU(d, b.gy.data() + p)),
              hn::IfThenElseZero(lanes, hn::LoadU(d, b.gz.data() + p)));
    }
}

void RateBlock(const PairGradients& pairs, const FluidState& fluid, float* rate, size_t begin,
               size_t end) {
    const hn::ScalableTag<float> d;
    using V = hn::Vec<decltype(d)>;
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    for (size_t i = begin; i < end; ++i) {
        const float vxi = vx[i], vyi = vy[i], vzi = vz[i];
        const V ux = hn::Set(d, vxi), uy = hn::Set(d, vyi), uz = hn::Set(d, vzi);
        V acc = hn::Zero(d);
        for_each_pair_of(
            d, pairs, i, pairs.first[i], pairs.split[i], [&](auto j, V gx, V gy, V gz) {
                const V dvx = hn::Sub(ux, hn::GatherIndex(d, vx, j));
                const V dvy = hn::Sub(uy, hn::GatherIndex(d, vy, j));
                const V dvz = hn::Sub(uz, hn::GatherIndex(d, vz, j));
                acc = hn::MulAdd(dvx, gx, hn::MulAdd(dvy, gy, hn::MulAdd(dvz, gz, acc)));
            });
        rate[i] = sum_lanes(d, acc) +
                  (vxi * pairs.wall_x[i] + vyi * pairs.wall_y[i] + vzi * pairs.wall_z[i]) -
                  pairs.wall_flux[i];
    }
}

void ImpulseBlock(const PairGradients& pairs, float dt, const float* kappa, const float* kappa_wall,
                  FluidState& fluid, size_t begin, size_t end) {
    const hn::ScalableTag<float> d;
    using V = hn::Vec<decltype(d)>;
    for (size_t i = begin; i < end; ++i) {
        const float ki = kappa[i];
        const V vki = hn::Set(d, ki);
        V sx = hn::Zero(d), sy = sx, sz = sx;
        for_each_pair_of(
            d, pairs, i, pairs.first[i], pairs.split[i], [&](auto j, V gx, V gy, V gz) {
                const V f = hn::Add(vki, hn::GatherIndex(d, kappa, j));
                sx = hn::MulAdd(f, gx, sx), sy = hn::MulAdd(f, gy, sy), sz = hn::MulAdd(f, gz, sz);
            });
        // The pressure walls' own kappa_b (sph/dfsph_stages.hpp).
        for_each_pair_of(d, pairs, i, pairs.split[i], pairs.last[i], [&](auto b, V gx, V gy, V gz) {
            const V f = hn::GatherIndex(d, kappa_wall, b);
            sx = hn::MulAdd(f, gx, sx), sy = hn::MulAdd(f, gy, sy), sz = hn::MulAdd(f, gz, sz);
        });
        // The boundary mirrors kappa_i (sph/dfsph_stages.cpp).
        const float s[3] = {sum_lanes(d, sx) + ki * pairs.wall_x[i],
                            sum_lanes(d, sy) + ki * pairs.wall_y[i],
                            sum_lanes(d, sz) + ki * pairs.wall_z[i]};
        fluid.vx[i] -= dt * s[0], fluid.vy[i] -= dt * s[1], fluid.vz[i] -= dt * s[2];
    }
}

void GatherBlock(const NeighbourSets& sets, const FluidParams& params, bool wall_pairs,
                 FluidState& fluid, PairGradients& pairs, float* alpha, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        gather_block<decltype(kernels)>(sets, params, wall_pairs, fluid, pairs, alpha, begin, end);
    });
}

// The pressure walls' rows for the wall particles [begin, end), one block: as
// gather_wall_block of sph/dfsph_stages.cpp.
template <class Kernels>
void gather_wall_block(const NeighbourSets& sets, const FluidParams& params, const float* share,
                       const FluidState& fluid, DfsphState::Walls& walls, size_t begin,
                       size_t end) {
    const KernelConstants& kc = params.kernel;
    const float m = fluid.mass, r2_min = 1e-12f * kc.h2;
    PairGradients& pairs = walls.pairs;
    PairGradients::Block& block = pairs.blocks[begin / kSimdBlock];
    block.used = 0;
    const BoundaryParticles& wp = sets.boundary;
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    for (size_t a = begin; a < end; ++a) {
        const size_t b = walls.active[a];
        const float px = wp.x[b], py = wp.y[b], pz = wp.z[b];
        block.make_room(candidate_count(sets.grid, sets.fluid_cells, px, py, pz));
        pairs.first[a] = uint32_t(block.used);
        float squares = 0.0f, fluid_sum = 0.0f;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m), vmin = hn::Set(d, r2_min);
            V sq = hn::Zero(d), rho = sq;
            for_each_near_vector(
                d, k, sets.grid, sets.fluid_cells, x, y, z, px, py, pz,
                [&](size_t j, auto near, V dx, V dy, V dz, V r2) {
                    rho = hn::Add(rho, hn::IfThenElseZero(near, Kernels::density(k, r2)));
                    const PairGradient<Kernels, decltype(d), decltype(near)> g(d, k, near, vmin, vm,
                                                                               dx, dy, dz, r2);
                    sq = hn::MulAdd(g.gx, g.gx, hn::MulAdd(g.gy, g.gy, hn::MulAdd(g.gz, g.gz, sq)));
                    append_pairs(d, block, j, g);
                });
            squares += sum_lanes(d, sq);
            fluid_sum += sum_lanes(d, rho);
        });
        pairs.split[a] = pairs.last[a] = uint32_t(block.used);
        walls.density[b] = share[b] + m * fluid_sum;
        walls.alpha[b] = squares > 0.0f ? std::min(1.0f / squares, walls.alpha_cap) : 0.0f;
    }
}

void GatherWallBlock(const NeighbourSets& sets, const FluidParams& params, const float* share,
                     const FluidState& fluid, DfsphState::Walls& walls, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        gather_wall_block<decltype(kernels)>(sets, params, share, fluid, walls, begin, end);
    });
}

// rate[active[a]] = -sum_j m v_j . grad W_bj for the active pressure walls [begin, end).
void WallRateBlock(const PairGradients& pairs, const uint32_t* active, const FluidState& fluid,
                   float* rate, size_t begin, size_t end) {
    const hn::ScalableTag<float> d;
    using V = hn::Vec<decltype(d)>;
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    for (size_t a = begin; a < end; ++a) {
        V acc = hn::Zero(d);
        for_each_pair_of(d, pairs, a, pairs.first[a], pairs.last[a], [&](auto j, V gx, V gy, V gz) {
            acc = hn::MulAdd(hn::GatherIndex(d, vx, j), gx, acc);
            acc = hn::MulAdd(hn::GatherIndex(d, vy, j), gy, acc);
            acc = hn::MulAdd(hn::GatherIndex(d, vz, j), gz, acc);
        });
        rate[active[a]] = -sum_lanes(d, acc);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(GatherBlock);
HWY_EXPORT(GatherWallBlock);
HWY_EXPORT(RateBlock);
HWY_EXPORT(WallRateBlock);
HWY_EXPORT(ImpulseBlock);

void simd_gather_pairs(const NeighbourSets& sets, const FluidParams& params, bool wall_pairs,
                       FluidState& fluid, PairGradients& pairs, float* alpha) {
    simd_dispatched_target();  // chooses the target once, before threads dispatch
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(GatherBlock)
        (sets, params, wall_pairs, fluid, pairs, alpha, begin, end);
    });
}

void simd_gather_wall_pairs(const NeighbourSets& sets, const FluidParams& params,
                            const float* share, const FluidState& fluid, DfsphState::Walls& walls) {
    simd_dispatched_target();
    for_each_particle_block(walls.active.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(GatherWallBlock)(sets, params, share, fluid, walls, begin, end);
    });
}

void simd_wall_density_rate(const PairGradients& pairs, const uint32_t* active,
                            const FluidState& fluid, float* rate) {
    simd_dispatched_target();
    for_each_particle_block(pairs.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(WallRateBlock)(pairs, active, fluid, rate, begin, end);
    });
}

void simd_density_rate(const PairGradients& pairs, const FluidState& fluid, float* rate) {
    simd_dispatched_target();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(RateBlock)(pairs, fluid, rate, begin, end);
    });
}

void simd_pressure_impulses(const PairGradients& pairs, float dt, const float* kappa,
                            const float* kappa_wall, FluidState& fluid) {
    simd_dispatched_target();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(ImpulseBlock)(pairs, dt, kappa, kappa_wall, fluid, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
