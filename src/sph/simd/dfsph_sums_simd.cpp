// SIMD versions of the DFSPH neighbour passes of sph/dfsph_stages.cpp (the scalar reference
// and its sources): the gathering of the step's pairs with the factor alpha (over the grid's
// candidate vectors), then the density rate and the pressure impulses over those pairs (one
// pair per 4-lane vector, sph/pair_gradients.hpp). Compiled once per Highway target and
// dispatched at run time like the WCSPH sums.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/dfsph_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sph/dfsph_stages.hpp"
#include "sph/simd/dfsph_sums_simd.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_dispatch.hpp"
#include "sph/simd/simd_kernels-inl.h"

#ifndef BUOY_COMPRESS_TABLE  // once, not per target
#define BUOY_COMPRESS_TABLE
namespace buoy {

// For each mask of up to 8 lanes (bit l for lane l), the lanes it holds in order, then the
// others: the permutation that packs a vector's pair lanes to its front. Highway 1.0's
// Compress keeps its own table of this in a local constexpr array, which GCC 12 copies onto
// the stack (1 KB by `rep movsq` on AVX2) at every call: that copy was two thirds of DFSPH's
// pair gathering on AVX2 (perf, seed20k), four times per candidate vector.
struct CompressOrders {
    uint8_t lanes[256][8];
};
constexpr CompressOrders make_compress_orders() {
    CompressOrders t{};
    for (int mask = 0; mask < 256; ++mask) {
        int k = 0;
        for (int lane = 0; lane < 8; ++lane)
            if ((mask >> lane) & 1) t.lanes[mask][k++] = uint8_t(lane);
        for (int lane = 0; lane < 8; ++lane)
            if (!((mask >> lane) & 1)) t.lanes[mask][k++] = uint8_t(lane);
    }
    return t;
}
// A mask below 16 lists lanes 0 … 3 first (its own lanes, then the others among 0 … 3), so
// 4-lane vectors use the same rows.
alignas(64) inline constexpr CompressOrders kCompressOrders = make_compress_orders();

}  // namespace buoy
#endif

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One boundary set (the walls, or the bodies' particles with their surface velocities).
struct SetRef {
    const NeighbourRuns* runs;                    // around the particle
    const float *x, *y, *z, *psi, *ux, *uy, *uz;  // ux etc. null for the walls
    size_t size;
    bool store;  // the pairs are kept (the pressure walls)
};

// Calls f(set) for the walls (their pairs kept when store_walls), then the bodies, with their
// runs around the particle.
template <class F>
HWY_INLINE void for_each_boundary_set(const NeighbourSets& sets, bool store_walls,
                                      const NeighbourRuns& wall_runs,
                                      const NeighbourRuns& body_runs, F&& f) {
    const BoundaryParticles& w = sets.boundary;
    f(SetRef{&wall_runs, w.x.data(), w.y.data(), w.z.data(), w.psi.data(), nullptr, nullptr,
             nullptr, w.size(), store_walls});
    if (sets.has_bodies()) {
        const BodyBoundary& b = *sets.bodies;
        const BoundaryParticles& q = b.particles;
        f(SetRef{&body_runs, q.x.data(), q.y.data(), q.z.data(), q.psi.data(), b.vx.data(),
                 b.vy.data(), b.vz.data(), q.size(), false});
    }
}

// How many candidates runs hold (a bound on the pairs found there).
HWY_INLINE size_t candidate_count(const NeighbourRuns& runs) {
    size_t candidates = 0;
    for (int r = 0; r < runs.count; ++r) candidates += runs.end[r] - runs.begin[r];
    return candidates;
}

// The targets of up to 8 float lanes permute by kCompressOrders; the others (AVX-512's
// 16 lanes, with its own compress instruction; one lane) keep Highway's Compress.
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
constexpr bool kLanePermutes = false;
#else
constexpr bool kLanePermutes = true;
#endif
template <class D>
constexpr bool permutes_compress() {
    return kLanePermutes && hn::MaxLanes(D()) >= 4 && hn::MaxLanes(D()) <= 8;
}

// The lane order that packs the lanes of `mask` to the front, and how many they are.
template <class D>
HWY_INLINE auto compress_permutation(D d, hn::Mask<D> mask) {
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, mask, bits);
    const hn::Rebind<uint8_t, D> du8;
    const hn::RebindToSigned<D> di;
    const auto lanes = hn::PromoteTo(di, hn::LoadU(du8, kCompressOrders.lanes[bits[0]]));
    struct Packed {
        decltype(hn::IndicesFromVec(d, lanes)) order;
        size_t count;
    };
    return Packed{hn::IndicesFromVec(d, lanes), size_t(hwy::PopCount(bits[0]))};
}

// Appends the pair lanes (indices j, j + 1, ... and gradients as (x, y, z, 0)) to the
// block's arrays, in lane order; the block has room for a full vector
// (PairGradients::Block::make_room), which is stored whole, the lanes past the pairs to be
// overwritten by the next.
template <class D, class P>
HWY_INLINE void append_pairs(D d, PairGradients::Block& block, ptrdiff_t j, const P& g) {
    const hn::RebindToSigned<D> di;
    // Iota(di, 0) is a constant; Iota(di, j) would fill the lanes through the stack, and the
    // vector load after 16 scalar stores stalls on store forwarding.
    const auto indices = hn::BitCast(d, hn::Add(hn::Iota(di, 0), hn::Set(di, int32_t(j))));
    float* out = block.g.data() + PairGradients::Block::kGradientFloats * block.used;
    if constexpr (permutes_compress<D>()) {
        // One lane permutation, shared by the four vectors.
        const auto packed = compress_permutation(d, g.pair);
        hn::StoreInterleaved4(hn::TableLookupLanes(g.gx, packed.order),
                              hn::TableLookupLanes(g.gy, packed.order),
                              hn::TableLookupLanes(g.gz, packed.order),
                              hn::TableLookupLanes(indices, packed.order), d, out);
        block.used += packed.count;
    } else {
        hn::StoreInterleaved4(hn::Compress(g.gx, g.pair), hn::Compress(g.gy, g.pair),
                              hn::Compress(g.gz, g.pair), hn::Compress(indices, g.pair), d, out);
        block.used += hn::CountTrue(d, g.pair);
    }
}

// Writes the pairs of the particles [begin, end), one block, with their density (as
// DensityBlock of sph/simd/density_sums_simd.cpp), neighbour count and alpha: the lanes of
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
    // Each set's runs once per query cell (they depend on the cell alone, and a cell's
    // particles are consecutive): for the room they need and for the walk.
    CellCoords cell{-1, -1, -1};
    NeighbourRuns fluid_runs, wall_runs, body_runs;
    size_t candidates = 0;
    for (size_t i = begin; i < end; ++i) {
        const float px = x[i], py = y[i], pz = z[i];
        if (const CellCoords c = query_cell(sets.grid, px, py, pz); !(c == cell)) {
            cell = c;
            fluid_runs = neighbour_runs(sets.grid, sets.fluid_cells, px, py, pz);
            wall_runs = neighbour_runs(sets.grid, sets.boundary_cells, px, py, pz);
            if (sets.has_bodies())
                body_runs = neighbour_runs(sets.grid, *sets.body_cells, px, py, pz);
            candidates = candidate_count(fluid_runs);
            if (wall_pairs) candidates += candidate_count(wall_runs);
        }
        block.make_room(candidates);  // kSlack covers a vector's overhang
        pairs.first[i] = uint32_t(block.used);
        float g[3] = {0, 0, 0}, squares = 0.0f, fluid_sum = 0.0f, boundary_sum = 0.0f;
        size_t count = 0;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m), vmin = hn::Set(d, r2_min);
            V sx = hn::Zero(d), sy = sx, sz = sx, sq = sx, rho = sx;
            for_each_near_vector_in(
                d, k, fluid_runs, x, y, z, px, py, pz,
                [&](ptrdiff_t j, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                    count += hn::CountTrue(d, near);
                    const PairGradient<Kernels, decltype(d), decltype(near)> g(d, k, near, vmin, vm,
                                                                               dx, dy, dz, r2);
                    rho = hn::Add(rho, g.density(k, near, r2));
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
        for_each_boundary_set(sets, wall_pairs, wall_runs, body_runs, [&](const SetRef& set) {
            const NeighbourRuns& runs = *set.runs;
            with_lanes_for(set.size, [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V vmin = hn::Set(d, r2_min);
                V sx = hn::Zero(d), sy = sx, sz = sx, sf = sx, rho = sx;
                for_each_near_vector_in(
                    d, k, runs, set.x, set.y, set.z, px, py, pz,
                    [&](ptrdiff_t j, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                        const V psi = hn::LoadU(d, set.psi + j);
                        count += hn::CountTrue(d, near);
                        const PairGradient<Kernels, decltype(d), decltype(near)> g(
                            d, k, near, vmin, psi, dx, dy, dz, r2);
                        rho = hn::Add(rho, hn::Mul(g.density(k, near, r2), psi));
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

// The pair passes: one pair per vector of 4 lanes (x, y, z, bits of j), the neighbour's
// velocity (x, y, z, 0) or kappa in one load. Highway's one-lane target has no such vector: its
// passes go through the same arithmetic lane by lane.
#if HWY_TARGET == HWY_SCALAR
struct QuadV {
    float lane[4];
};
HWY_INLINE QuadV load_quad(const float* p) {
    return {{p[0], p[1], p[2], p[3]}};
}
HWY_INLINE QuadV load_gradient(const float* p) {
    return {{p[0], p[1], p[2], 0.0f}};
}
HWY_INLINE QuadV splat_quad(float v) {
    return {{v, v, v, v}};
}
HWY_INLINE QuadV zero_quad() {
    return splat_quad(0.0f);
}
HWY_INLINE QuadV add(QuadV a, QuadV b) {
    for (int c = 0; c < 4; ++c) a.lane[c] += b.lane[c];
    return a;
}
HWY_INLINE QuadV sub(QuadV a, QuadV b) {
    for (int c = 0; c < 4; ++c) a.lane[c] -= b.lane[c];
    return a;
}
HWY_INLINE QuadV mul_add(QuadV a, QuadV b, QuadV acc) {
    for (int c = 0; c < 4; ++c) acc.lane[c] += a.lane[c] * b.lane[c];
    return acc;
}
HWY_INLINE void store_quad(QuadV v, float* p) {
    for (int c = 0; c < 4; ++c) p[c] = v.lane[c];
}
#else
using QuadV = hn::Vec<hn::FixedTag<float, 4> >;
HWY_INLINE QuadV load_quad(const float* p) {
    return hn::LoadU(hn::FixedTag<float, 4>(), p);
}
// A pair's gradient, (x, y, z, 0): its 4th lane, the neighbour's index, masked off.
HWY_INLINE QuadV load_gradient(const float* p) {
    const hn::FixedTag<float, 4> d;
    return hn::IfThenElseZero(hn::FirstN(d, 3), hn::LoadU(d, p));
}
HWY_INLINE QuadV splat_quad(float v) {
    return hn::Set(hn::FixedTag<float, 4>(), v);
}
HWY_INLINE QuadV zero_quad() {
    return hn::Zero(hn::FixedTag<float, 4>());
}
HWY_INLINE QuadV add(QuadV a, QuadV b) {
    return hn::Add(a, b);
}
HWY_INLINE QuadV sub(QuadV a, QuadV b) {
    return hn::Sub(a, b);
}
HWY_INLINE QuadV mul_add(QuadV a, QuadV b, QuadV acc) {
    return hn::MulAdd(a, b, acc);
}
HWY_INLINE void store_quad(QuadV v, float* p) {
    hn::StoreU(v, hn::FixedTag<float, 4>(), p);
}
#endif

constexpr size_t kQuad = PairGradients::Block::kGradientFloats;

// The sum of a quad's lanes (the 4th is 0 in the pair passes' sums).
HWY_INLINE float quad_sum(QuadV v) {
    float s[4];
    store_quad(v, s);
    return (s[0] + s[1]) + (s[2] + s[3]);
}

// acc + sum over the pairs [first, last) of particle i's block of term(neighbour, gradient),
// two pairs at a time into two accumulators (the loads of one pair do not wait for the sum of
// the other).
template <class Term>
HWY_INLINE QuadV sum_pairs(const PairGradients& pairs, size_t i, size_t first, size_t last,
                           QuadV acc, Term&& term) {
    const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
    QuadV other = zero_quad();
    size_t p = first;
    for (; p + 2 <= last; p += 2) {
        acc = term(size_t(b.neighbour(p)), load_gradient(b.gradient(p)), acc);
        other = term(size_t(b.neighbour(p + 1)), load_gradient(b.gradient(p + 1)), other);
    }
    if (p < last) acc = term(size_t(b.neighbour(p)), load_gradient(b.gradient(p)), acc);
    return add(acc, other);
}

// rate[i] = sum_j (v_i - v_j) . m grad W_ij + the boundary's share, v as (x, y, z, 0).
void RateBlock(const PairGradients& pairs, const float* velocity4, float* rate, size_t begin,
               size_t end) {
    for (size_t i = begin; i < end; ++i) {
        const QuadV vi = load_quad(velocity4 + kQuad * i);
        const QuadV sum =
            sum_pairs(pairs, i, pairs.first[i], pairs.split[i], zero_quad(),
                      [&](ptrdiff_t j, QuadV g, QuadV acc) BUOY_LAMBDA_INLINE {
                          return mul_add(sub(vi, load_quad(velocity4 + kQuad * j)), g, acc);
                      });
        float v[4];
        store_quad(vi, v);
        rate[i] = quad_sum(sum) +
                  (v[0] * pairs.wall_x[i] + v[1] * pairs.wall_y[i] + v[2] * pairs.wall_z[i]) -
                  pairs.wall_flux[i];
    }
}

void ImpulseBlock(const PairGradients& pairs, float dt, const float* kappa, const float* kappa_wall,
                  FluidState& fluid, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
        const float ki = kappa[i];
        const QuadV vki = splat_quad(ki);
        QuadV sum = sum_pairs(pairs, i, pairs.first[i], pairs.split[i], zero_quad(),
                              [&](ptrdiff_t j, QuadV g, QuadV acc) BUOY_LAMBDA_INLINE {
                                  return mul_add(add(vki, splat_quad(kappa[j])), g, acc);
                              });
        // The pressure walls' own kappa_b (sph/dfsph_stages.hpp).
        sum = sum_pairs(pairs, i, pairs.split[i], pairs.last[i], sum,
                        [&](size_t b, QuadV g, QuadV acc) BUOY_LAMBDA_INLINE {
                            return mul_add(splat_quad(kappa_wall[b]), g, acc);
                        });
        // The boundary mirrors kappa_i (sph/dfsph_stages.cpp).
        float s[4];
        store_quad(sum, s);
        fluid.vx[i] -= dt * (s[0] + ki * pairs.wall_x[i]);
        fluid.vy[i] -= dt * (s[1] + ki * pairs.wall_y[i]);
        fluid.vz[i] -= dt * (s[2] + ki * pairs.wall_z[i]);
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
    CellCoords cell{-1, -1, -1};  // the runs are found once per query cell, as above
    NeighbourRuns runs;
    size_t candidates = 0;
    for (size_t a = begin; a < end; ++a) {
        const size_t b = walls.active[a];
        const float px = wp.x[b], py = wp.y[b], pz = wp.z[b];
        if (const CellCoords c = query_cell(sets.grid, px, py, pz); !(c == cell)) {
            cell = c;
            runs = neighbour_runs(sets.grid, sets.fluid_cells, px, py, pz);
            candidates = candidate_count(runs);
        }
        block.make_room(candidates);
        pairs.first[a] = uint32_t(block.used);
        float squares = 0.0f, fluid_sum = 0.0f;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vm = hn::Set(d, m), vmin = hn::Set(d, r2_min);
            V sq = hn::Zero(d), rho = sq;
            for_each_near_vector_in(
                d, k, runs, x, y, z, px, py, pz,
                [&](ptrdiff_t j, auto near, V dx, V dy, V dz, V r2) BUOY_LAMBDA_INLINE {
                    const PairGradient<Kernels, decltype(d), decltype(near)> g(d, k, near, vmin, vm,
                                                                               dx, dy, dz, r2);
                    rho = hn::Add(rho, g.density(k, near, r2));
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
void WallRateBlock(const PairGradients& pairs, const uint32_t* active, const float* velocity4,
                   float* rate, size_t begin, size_t end) {
    for (size_t a = begin; a < end; ++a) {
        const QuadV sum = sum_pairs(pairs, a, pairs.first[a], pairs.last[a], zero_quad(),
                                    [&](ptrdiff_t j, QuadV g, QuadV acc) BUOY_LAMBDA_INLINE {
                                        return mul_add(load_quad(velocity4 + kQuad * j), g, acc);
                                    });
        rate[active[a]] = -quad_sum(sum);
    }
}

// DFSPH's non-pressure accelerations over the step's fluid pairs (nothing has moved since
// they were gathered): the viscosity and the artificial viscosity of the WCSPH force pass,
//   a_i += m mu / (rho_i rho_j) (u_j - u_i) lap W_ij   (Müller et al. 2003, eq. 14),
//   a_i -= m Pi_ij grad W_ij with Pi_ij = -nu min(u_ij . x_ij, 0) / (|x_ij|^2 + 0.01 h^2),
//          nu = 2 alpha h_s c / (rho_i + rho_j)      (Monaghan 1992, eq. 4.2),
// as sph/wcsph_stages.cpp sums them. The stored m grad W_ij gives the artificial term
// directly; the viscosity needs r, from the neighbour's position. Four pairs at a time: the
// neighbours' (x, y, z, rho) and (vx, vy, vz, 0) are loaded as 4-lane rows and transposed,
// so that each term runs on four pairs per instruction.
struct ViscousConstants {
    float m_mu_lap;   // m mu 45 / (pi h^6), times (h - r) / (rho_i rho_j)
    float alpha_hc2;  // 2 alpha h_s c, h_s = h / 2 (as the force pass)
    float h, eps_h2, r2_min;
    bool artificial;
};

ViscousConstants viscous_constants(const FluidParams& params, float mass) {
    const KernelConstants& k = params.kernel;
    ViscousConstants c;
    c.m_mu_lap = mass * params.viscosity * k.visc_lap;
    c.alpha_hc2 = params.artificial_viscosity * k.h * params.speed_of_sound;
    c.artificial = c.alpha_hc2 > 0.0f;
    c.h = k.h, c.eps_h2 = 0.01f * k.h2, c.r2_min = 1e-12f * k.h2;
    return c;
}

#if HWY_TARGET == HWY_SCALAR
// One pair at a time, the same terms.
void ViscousBlock(const PairGradients& pairs, const float* position4, const float* velocity4,
                  const FluidParams& params, FluidState& fluid, size_t begin, size_t end) {
    const ViscousConstants c = viscous_constants(params, fluid.mass);
    for (size_t i = begin; i < end; ++i) {
        const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
        const float* pi = position4 + kQuad * i;
        const float* vi = velocity4 + kQuad * i;
        const float visc_i = c.m_mu_lap / pi[3];
        float ax = 0.0f, ay = 0.0f, az = 0.0f;
        for (uint32_t p = pairs.first[i]; p < pairs.split[i]; ++p) {
            const size_t j = size_t(b.neighbour(p));
            const float* g = b.gradient(p);
            const float* pj = position4 + kQuad * j;
            const float* vj = velocity4 + kQuad * j;
            const float dx = pi[0] - pj[0], dy = pi[1] - pj[1], dz = pi[2] - pj[2];
            const float dvx = vi[0] - vj[0], dvy = vi[1] - vj[1], dvz = vi[2] - vj[2];
            const float r2 = (dx * dx + dy * dy) + dz * dz;
            const float r = std::sqrt(std::max(r2, c.r2_min));
            const float fv = visc_i * ((c.h - r) / pj[3]);
            float coef = 0.0f;
            const float approach = dvx * dx + dvy * dy + dvz * dz;
            if (c.artificial && approach < 0.0f)
                coef = c.alpha_hc2 * approach / ((pi[3] + pj[3]) * (r2 + c.eps_h2));
            ax += coef * g[0] - fv * dvx, ay += coef * g[1] - fv * dvy;
            az += coef * g[2] - fv * dvz;
        }
        fluid.ax[i] = ax, fluid.ay[i] = ay, fluid.az[i] = az;
    }
}
#else
// Rows a, b, c, e of four lanes each become its columns.
HWY_INLINE void transpose_quads(QuadV& a, QuadV& b, QuadV& c, QuadV& e) {
    const hn::FixedTag<float, 4> d;
    const QuadV t0 = hn::InterleaveLower(d, a, b), t1 = hn::InterleaveLower(d, c, e);
    const QuadV t2 = hn::InterleaveUpper(d, a, b), t3 = hn::InterleaveUpper(d, c, e);
    a = hn::ConcatLowerLower(d, t1, t0), b = hn::ConcatUpperUpper(d, t1, t0);
    c = hn::ConcatLowerLower(d, t3, t2), e = hn::ConcatUpperUpper(d, t3, t2);
}

void ViscousBlock(const PairGradients& pairs, const float* position4, const float* velocity4,
                  const FluidParams& params, FluidState& fluid, size_t begin, size_t end) {
    const hn::FixedTag<float, 4> d;
    using V = QuadV;
    const ViscousConstants c = viscous_constants(params, fluid.mass);
    const KernelVectors<decltype(d)> k(d, params.kernel);
    const V vmin = hn::Set(d, c.r2_min), eps_h2 = hn::Set(d, c.eps_h2);
    const V alpha_hc2 = hn::Set(d, c.alpha_hc2);
    for (size_t i = begin; i < end; ++i) {
        const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
        const float* pi = position4 + kQuad * i;
        const float* vi = velocity4 + kQuad * i;
        const V xi = hn::Set(d, pi[0]), yi = hn::Set(d, pi[1]), zi = hn::Set(d, pi[2]);
        const V rhoi = hn::Set(d, pi[3]);
        const V vxi = hn::Set(d, vi[0]), vyi = hn::Set(d, vi[1]), vzi = hn::Set(d, vi[2]);
        const V visc_i = hn::Set(d, c.m_mu_lap / pi[3]);
        V ax = hn::Zero(d), ay = ax, az = ax;
        // Pairs [p, p + n), n <= 4; a missing pair's lanes take particle i itself (r = 0,
        // finite) and are masked off.
        auto four_pairs = [&](uint32_t p, uint32_t n) HWY_ATTR {
            V g[4], pj[4], vj[4];
            for (uint32_t q = 0; q < 4; ++q) {
                const bool pair = q < n;
                const size_t j = pair ? size_t(b.neighbour(p + q)) : i;
                g[q] = pair ? load_quad(b.gradient(p + q)) : hn::Zero(d);
                pj[q] = load_quad(position4 + kQuad * j);
                vj[q] = load_quad(velocity4 + kQuad * j);
            }
            transpose_quads(g[0], g[1], g[2], g[3]);      // m grad W: x, y, z, (index bits)
            transpose_quads(pj[0], pj[1], pj[2], pj[3]);  // x, y, z, rho of the neighbours
            transpose_quads(vj[0], vj[1], vj[2], vj[3]);  // vx, vy, vz, 0
            const auto lanes = hn::FirstN(d, n);
            const V dx = hn::Sub(xi, pj[0]), dy = hn::Sub(yi, pj[1]), dz = hn::Sub(zi, pj[2]);
            const V dvx = hn::Sub(vxi, vj[0]), dvy = hn::Sub(vyi, vj[1]), dvz = hn::Sub(vzi, vj[2]);
            const V r2 = squared_norm(dx, dy, dz);
            const V safe_r2 = hn::Max(r2, vmin);
            const V r = hn::Mul(safe_r2, reciprocal_sqrt(d, safe_r2));
            const V fv = hn::IfThenElseZero(
                lanes, hn::Mul(visc_i, hn::Mul(hn::Sub(k.h, r), reciprocal(d, pj[3]))));
            ax = hn::NegMulAdd(fv, dvx, ax);
            ay = hn::NegMulAdd(fv, dvy, ay);
            az = hn::NegMulAdd(fv, dvz, az);
            if (c.artificial) {
                const V approach = hn::MulAdd(dvx, dx, hn::MulAdd(dvy, dy, hn::Mul(dvz, dz)));
                const V coef =
                    hn::Mul(hn::Mul(alpha_hc2, approach),
                            reciprocal(d, hn::Mul(hn::Add(rhoi, pj[3]), hn::Add(r2, eps_h2))));
                const V applied =
                    hn::IfThenElseZero(hn::And(lanes, hn::Lt(approach, k.zero)), coef);
                ax = hn::MulAdd(applied, g[0], ax);
                ay = hn::MulAdd(applied, g[1], ay);
                az = hn::MulAdd(applied, g[2], az);
            }
        };
        const uint32_t split = pairs.split[i];
        uint32_t p = pairs.first[i];
        for (; p + 4 <= split; p += 4) four_pairs(p, 4);
        if (p < split) four_pairs(p, split - p);
        fluid.ax[i] = hn::GetLane(hn::SumOfLanes(d, ax));
        fluid.ay[i] = hn::GetLane(hn::SumOfLanes(d, ay));
        fluid.az[i] = hn::GetLane(hn::SumOfLanes(d, az));
    }
}
#endif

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
HWY_EXPORT(ViscousBlock);

void simd_gather_pairs(const NeighbourSets& sets, const FluidParams& params, bool wall_pairs,
                       FluidState& fluid, PairGradients& pairs, float* alpha) {
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(GatherBlock, params.simd)
        (sets, params, wall_pairs, fluid, pairs, alpha, begin, end);
    });
}

void simd_gather_wall_pairs(const NeighbourSets& sets, const FluidParams& params,
                            const float* share, const FluidState& fluid, DfsphState::Walls& walls) {
    for_each_particle_block(walls.active.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(GatherWallBlock, params.simd)(sets, params, share, fluid, walls, begin, end);
    });
}

void simd_wall_density_rate_block(const SimdChoice& simd, const PairGradients& pairs,
                                  const uint32_t* active, const float* velocity4, float* rate,
                                  size_t begin, size_t end) {
    BUOY_DISPATCH(WallRateBlock, simd)(pairs, active, velocity4, rate, begin, end);
}

void simd_density_rate_block(const SimdChoice& simd, const PairGradients& pairs,
                             const float* velocity4, float* rate, size_t begin, size_t end) {
    BUOY_DISPATCH(RateBlock, simd)(pairs, velocity4, rate, begin, end);
}

void simd_pressure_impulses_block(const SimdChoice& simd, const PairGradients& pairs, float dt,
                                  const float* kappa, const float* kappa_wall, FluidState& fluid,
                                  size_t begin, size_t end) {
    BUOY_DISPATCH(ImpulseBlock, simd)(pairs, dt, kappa, kappa_wall, fluid, begin, end);
}

void simd_viscous_accelerations(const PairGradients& pairs, const float* position4,
                                const float* velocity4, const FluidParams& params,
                                FluidState& fluid) {
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(ViscousBlock, params.simd)
        (pairs, position4, velocity4, params, fluid, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
