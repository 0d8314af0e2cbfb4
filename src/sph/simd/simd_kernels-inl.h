// Per-target building blocks of the SIMD neighbour sums (Highway's -inl.h pattern: included
// once per target by each file that foreach_target.h compiles): the kernels lane-wise, and
// the loop over a particle's candidate neighbours in vectors of contiguous loads.
//
// A run's last, partial vector is loaded so that it ends at the run's end (its leading lanes
// repeat particles already visited and are masked off), so no load leaves the arrays; sets
// smaller than one vector are visited one lane at a time (with_lanes_for).
#if defined(BUOY_SPH_SIMD_SIMD_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BUOY_SPH_SIMD_SIMD_KERNELS_INL_H_
#undef BUOY_SPH_SIMD_SIMD_KERNELS_INL_H_
#else
#define BUOY_SPH_SIMD_SIMD_KERNELS_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <type_traits>

#include "sph/grid.hpp"
#include "sph/kernel_pairs.hpp"
#include "sph/pair_visit_log.hpp"
#include "sph/simd/particle_blocks.hpp"

// A lambda that the compiler must inline where it is called: the neighbour loops' visits,
// whose per-particle sums then stay in registers across the candidate vectors.
#ifndef BUOY_LAMBDA_INLINE
#define BUOY_LAMBDA_INLINE __attribute__((always_inline))
#endif

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// 1 / sqrt(x) and 1 / x to about float precision: the hardware estimate and one Newton step
// (the estimates alone have 12 to 14 bits), much cheaper than sqrt and div on wide vectors.
// The portable targets' estimates are coarser, and they have no wide units: exact there.
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
template <class D, class V>
HWY_INLINE V reciprocal_sqrt(D d, V x) {
    return hn::Div(hn::Set(d, 1.0f), hn::Sqrt(x));
}
template <class D, class V>
HWY_INLINE V reciprocal(D d, V x) {
    return hn::Div(hn::Set(d, 1.0f), x);
}
#else
template <class D, class V>
HWY_INLINE V reciprocal_sqrt(D d, V x) {
    const V y = hn::ApproximateReciprocalSqrt(x);
    // y (3 - x y^2) / 2
    return hn::Mul(hn::Mul(hn::Set(d, 0.5f), y), hn::NegMulAdd(hn::Mul(x, y), y, hn::Set(d, 3.0f)));
}
template <class D, class V>
HWY_INLINE V reciprocal(D d, V x) {
    const V y = hn::ApproximateReciprocal(x);
    return hn::Mul(y, hn::NegMulAdd(x, y, hn::Set(d, 2.0f)));  // y (2 - x y)
}
#endif

// The sum of a vector's lanes.
template <class D>
HWY_INLINE float sum_lanes(D d, hn::Vec<D> v) {
    return hn::GetLane(hn::SumOfLanes(d, v));
}

// dx^2 + dy^2 + dz^2 rounded exactly as the scalar reference rounds it (no fused
// multiply-add), so that both find the very same pairs within h.
template <class V>
HWY_INLINE V squared_norm(V dx, V dy, V dz) {
    return hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
}

// The kernel constants of sph/kernels.hpp, broadcast once per particle block.
template <class D>
struct KernelVectors {
    using V = hn::Vec<D>;
    V zero, one, half, h, inv_h, h2, tiny;
    V cubic, cubic2, cubic6;           // 8/(pi h^3) and 2 and 6 times it
    V cubic_dw_inner, cubic_dw_outer;  // 6 cubic / h^2; -6 cubic / h
    V spiky, spiky_grad, poly6, poly6_grad;

    KernelVectors(D d, const KernelConstants& k)
        : zero(hn::Zero(d)),
          one(hn::Set(d, 1.0f)),
          half(hn::Set(d, 0.5f)),
          h(hn::Set(d, k.h)),
          inv_h(hn::Set(d, 1.0f / k.h)),
          h2(hn::Set(d, k.h2)),
          tiny(hn::Set(d, 1e-30f)),
          cubic(hn::Set(d, k.cubic)),
          cubic2(hn::Set(d, 2.0f * k.cubic)),
          cubic6(hn::Set(d, 6.0f * k.cubic)),
          cubic_dw_inner(hn::Set(d, 6.0f * k.cubic / k.h2)),
          cubic_dw_outer(hn::Set(d, -6.0f * k.cubic / k.h)),
          spiky(hn::Set(d, k.spiky)),
          spiky_grad(hn::Set(d, k.spiky_grad)),
          poly6(hn::Set(d, k.poly6)),
          poly6_grad(hn::Set(d, k.poly6_grad)) {}
};

// |x| from |x|^2, 0 at 0.
template <class D, class V>
HWY_INLINE V distance(const KernelVectors<D>& k, V r2) {
    return hn::Mul(r2, reciprocal_sqrt(D(), hn::Max(r2, k.tiny)));
}

// The kernel pairs of sph/kernel_pairs.hpp, lane-wise; grad_over_r takes r and 1 / r. Lanes
// outside the support give values that the callers mask off; none traps (no FP exceptions
// are enabled).
struct CubicSimd {
    // W = cubic (6 (q^3 - q^2) + 1) for q <= 1/2, 2 cubic (1 - q)^3 up to q = 1.
    template <class D, class V>
    static V density(const KernelVectors<D>& k, V r2) {
        return density_at(k, distance(k, r2), r2);
    }
    // The same from r (and r^2), where the caller has r already.
    template <class D, class V>
    static V density_at(const KernelVectors<D>& k, V r, V /*r2*/) {
        const V q = hn::Mul(r, k.inv_h);
        const V inner = hn::MulAdd(hn::Mul(k.cubic6, hn::Mul(q, q)), hn::Sub(q, k.one), k.cubic);
        const V d = hn::Max(hn::Sub(k.one, q), k.zero);
        const V outer = hn::Mul(k.cubic2, hn::Mul(d, hn::Mul(d, d)));
        return hn::IfThenElse(hn::Le(q, k.half), inner, outer);
    }
    // W'(r) / r: 6 cubic (3 q - 2) / h^2 for q <= 1/2 (r cancels), -6 cubic (1 - q)^2 / (h r).
    template <class D, class V>
    static V grad_over_r(const KernelVectors<D>& k, V r, V inv_r) {
        const V q = hn::Mul(r, k.inv_h);
        const V inner =
            hn::Mul(k.cubic_dw_inner, hn::MulSub(hn::Set(D(), 3.0f), q, hn::Set(D(), 2.0f)));
        const V d = hn::Max(hn::Sub(k.one, q), k.zero);
        const V outer = hn::Mul(hn::Mul(k.cubic_dw_outer, hn::Mul(d, d)), inv_r);
        return hn::IfThenElse(hn::Le(q, k.half), inner, outer);
    }
};

struct SpikySimd {
    template <class D, class V>
    static V density(const KernelVectors<D>& k, V r2) {
        return density_at(k, distance(k, r2), r2);
    }
    template <class D, class V>
    static V density_at(const KernelVectors<D>& k, V r, V /*r2*/) {
        const V d = hn::Max(hn::Sub(k.h, r), k.zero);
        return hn::Mul(k.spiky, hn::Mul(d, hn::Mul(d, d)));
    }
    template <class D, class V>
    static V grad_over_r(const KernelVectors<D>& k, V r, V inv_r) {
        const V d = hn::Max(hn::Sub(k.h, r), k.zero);
        return hn::Mul(hn::Mul(k.spiky_grad, hn::Mul(d, d)), inv_r);
    }
};

struct Poly6SpikySimd {
    template <class D, class V>
    static V density(const KernelVectors<D>& k, V r2) {
        const V d = hn::Max(hn::Sub(k.h2, r2), k.zero);
        return hn::Mul(k.poly6, hn::Mul(d, hn::Mul(d, d)));
    }
    template <class D, class V>
    static V density_at(const KernelVectors<D>& k, V /*r*/, V r2) {
        return density(k, r2);
    }
    template <class D, class V>
    static V grad_over_r(const KernelVectors<D>& k, V r, V inv_r) {
        return SpikySimd::grad_over_r(k, r, inv_r);
    }
};

template <class F>
HWY_INLINE void with_simd_kernels(KernelPair pair, F&& f) {
    switch (pair) {
        case KernelPair::Spiky:
            return f(SpikySimd{});
        case KernelPair::Poly6Spiky:
            return f(Poly6SpikySimd{});
        case KernelPair::Cubic:
            break;
    }
    f(CubicSimd{});
}

// The first candidate of a run's last vector, which ends at the run's end, so that no load
// passes the arrays' end (the set must hold at least Lanes(d) particles); where that is
// within the first vector of one process's arrays, it starts at their first particle. A
// split run's fluid holds its first cell later than one process does (runs.first_index) or
// earlier: such a vector starts where one process's would, before this process's arrays if
// need be, in their front padding (base/padded_vector.hpp). Every candidate then has the lane
// it has on one process, and the lanes' sums round alike.
HWY_INLINE ptrdiff_t last_vector_start(ptrdiff_t end, ptrdiff_t lanes, ptrdiff_t first_index) {
    return end + first_index >= lanes ? end - lanes : -first_index;
}

// Calls visit(start, lanes) for vectors of candidates [start, start + Lanes(d)) covering runs
// (neighbour_runs around a point); `lanes` masks off the lanes outside the current run. Each
// run's last vector ends at its end (last_vector_start). One call site of visit, so that it
// is inlined and the sums stay in registers.
template <class D, class Visit>
HWY_INLINE void for_each_candidate_vector_in(D d, const NeighbourRuns& runs, Visit&& visit) {
    const ptrdiff_t n = ptrdiff_t(hn::Lanes(d)), first_index = ptrdiff_t(runs.first_index);
    for (int r = 0; r < runs.count; ++r) {
        const ptrdiff_t end = ptrdiff_t(runs.end[r]);
        for (ptrdiff_t j = ptrdiff_t(runs.begin[r]); j < end; j += n) {
            const ptrdiff_t start = j + n <= end ? j : last_vector_start(end, n, first_index);
            visit(start,
                  hn::AndNot(hn::FirstN(d, size_t(j - start)), hn::FirstN(d, size_t(end - start))));
        }
    }
}

// for_each_candidate_vector_in over the runs of the 27 cells around p.
template <class D, class Visit>
HWY_INLINE void for_each_candidate_vector(D d, const GridGeometry& g, const CellRanges& cells,
                                          float px, float py, float pz, Visit&& visit) {
    const NeighbourRuns runs = neighbour_runs(g, cells, px, py, pz);
    for_each_candidate_vector_in(d, runs, visit);
}

// Calls visit(j, near, dx, dy, dz, r2) for the candidate vectors of one set's runs around p
// (neighbour_runs) that hold a particle within h: (dx, dy, dz) = p - x_j, r^2, and `near` the
// lanes within h. The prologue of every density-like sum.
template <class D, class Visit>
HWY_INLINE void for_each_near_vector_in(D d, const KernelVectors<D>& k, const NeighbourRuns& runs,
                                        const float* x, const float* y, const float* z, float px,
                                        float py, float pz, Visit&& visit) {
    using V = hn::Vec<D>;
    const V vx = hn::Set(d, px), vy = hn::Set(d, py), vz = hn::Set(d, pz);
    for_each_candidate_vector_in(d, runs, [&](ptrdiff_t j, auto lanes) BUOY_LAMBDA_INLINE {
        const V dx = hn::Sub(vx, hn::LoadU(d, x + j));
        const V dy = hn::Sub(vy, hn::LoadU(d, y + j));
        const V dz = hn::Sub(vz, hn::LoadU(d, z + j));
        const V r2 = squared_norm(dx, dy, dz);
        const auto near = hn::And(lanes, hn::Lt(r2, k.h2));
        if (hn::AllFalse(d, near)) return;
        visit(j, near, dx, dy, dz, r2);
    });
}

// for_each_near_vector_in over the runs of one set around p.
template <class D, class Visit>
HWY_INLINE void for_each_near_vector(D d, const KernelVectors<D>& k, const GridGeometry& g,
                                     const CellRanges& cells, const float* x, const float* y,
                                     const float* z, float px, float py, float pz, Visit&& visit) {
    const NeighbourRuns runs = neighbour_runs(g, cells, px, py, pz);
    for_each_near_vector_in(d, k, runs, x, y, z, px, py, pz, visit);
}

// Groups: the particles of one query cell have the same candidate vectors, so a group of G of
// them (consecutive in the cell-sorted order) loads each vector once and tests it against all
// G. Every particle of the group sees the vectors in the same order as alone, and a vector
// that holds none of its neighbours adds only zeros to its sums, so each particle's sums are
// bitwise those it gets alone. kMaxGroup keeps a group's sums within the 32 vector registers.
// Only the wide targets take groups: each group size is another copy of every sum, and the
// narrow targets (SSE4, the portable ones) are for old CPUs and the tests' comparisons, where
// one particle at a time keeps the build short (this file's compile: 67 s with groups on every
// target, 52 s so).
#if HWY_TARGET <= HWY_AVX2
constexpr size_t kMaxGroup = 4;
#else
constexpr size_t kMaxGroup = 1;
#endif

// Calls f(std::integral_constant<int, n>) for n = 1 ... MaxGroup (n at most MaxGroup).
template <size_t MaxGroup = kMaxGroup, class F>
HWY_INLINE void with_group_size(size_t n, F&& f) {
    if constexpr (MaxGroup >= 4)
        if (n == 4) return f(std::integral_constant<int, 4>{});
    if constexpr (MaxGroup >= 3)
        if (n == 3) return f(std::integral_constant<int, 3>{});
    if constexpr (MaxGroup >= 2)
        if (n == 2) return f(std::integral_constant<int, 2>{});
    f(std::integral_constant<int, 1>{});
}

// Calls group(first, size) over the particles [begin, end) of a cell-sorted set at x, y, z,
// in groups of consecutive particles of one query cell, at most max_group (and MaxGroup)
// each, with size an integral_constant.
template <size_t MaxGroup = kMaxGroup, class Group>
HWY_INLINE void for_each_cell_group(const GridGeometry& g, const float* x, const float* y,
                                    const float* z, size_t begin, size_t end, size_t max_group,
                                    Group&& group) {
    max_group = std::min(max_group, MaxGroup);
    for (size_t i = begin; i < end;) {
        const size_t n = same_cell_count(g, x, y, z, i, std::min(end, i + max_group));
        with_group_size<MaxGroup>(n, [&](auto size) { group(i, size); });
        i += n;
    }
}

// for_each_near_vector for a group of G particles at (px[q], py[q], pz[q]) of one query cell:
// visit(j, near, dx, dy, dz, r2) gets arrays of G masks and vectors, one per particle, for
// every candidate vector that holds a neighbour of any of them.
template <int G, class D, class Visit>
HWY_INLINE void for_each_near_vector_of_group(D d, const KernelVectors<D>& k, const GridGeometry& g,
                                              const CellRanges& cells, const float* x,
                                              const float* y, const float* z, const float* px,
                                              const float* py, const float* pz, Visit&& visit) {
    using V = hn::Vec<D>;
    using M = hn::Mask<D>;
    V vx[G], vy[G], vz[G];
    for (int q = 0; q < G; ++q)
        vx[q] = hn::Set(d, px[q]), vy[q] = hn::Set(d, py[q]), vz[q] = hn::Set(d, pz[q]);
    for_each_candidate_vector(
        d, g, cells, px[0], py[0], pz[0], [&](ptrdiff_t j, auto lanes) BUOY_LAMBDA_INLINE {
            const V xj = hn::LoadU(d, x + j), yj = hn::LoadU(d, y + j), zj = hn::LoadU(d, z + j);
            V dx[G], dy[G], dz[G], r2[G];
            M near[G];
            for (int q = 0; q < G; ++q) {
                dx[q] = hn::Sub(vx[q], xj), dy[q] = hn::Sub(vy[q], yj), dz[q] = hn::Sub(vz[q], zj);
                r2[q] = squared_norm(dx[q], dy[q], dz[q]);
                near[q] = hn::And(lanes, hn::Lt(r2[q], k.h2));
            }
            M any = near[0];
            for (int q = 1; q < G; ++q) any = hn::Or(any, near[q]);
            if (hn::AllFalse(d, any)) return;
            visit(j, near, dx, dy, dz, r2);
        });
}

// Turns the visit of a pair sum into that of a near-vector walk: visit(j, pair, dx, dy, dz,
// r2, r, inv_r) with arrays of G, `pair` the lanes within h and not closer than r2_min (no
// direction there), r and 1 / r finite in every lane.
template <int G, class D, class Visit>
HWY_INLINE auto pair_visit(D d, float r2_min, Visit& visit) {
    using V = hn::Vec<D>;
    using M = hn::Mask<D>;
    return [d, &visit, vmin = hn::Set(d, r2_min)](ptrdiff_t j, const M* near, const V* dx,
                                                  const V* dy, const V* dz, const V* r2)
               BUOY_LAMBDA_INLINE {
                   M pair[G];
                   V r[G], inv_r[G];
                   for (int q = 0; q < G; ++q) {
                       pair[q] = hn::And(near[q], hn::Ge(r2[q], vmin));
                       const V safe_r2 = hn::Max(r2[q], vmin);  // the same in the lanes of `pair`
                       inv_r[q] = reciprocal_sqrt(d, safe_r2);
                       r[q] = hn::Mul(safe_r2, inv_r[q]);
                   }
                   visit(j, pair, dx, dy, dz, r2, r, inv_r);
               };
}

// Calls visit(j, pair, dx, dy, dz, r2, r, inv_r) for the candidate vectors of one set that hold
// a pair for any of a group of G particles of one query cell, with arrays of G, one per
// particle: (dx, dy, dz) = p - x_j, r^2, r and 1 / r (pair_visit). The prologue of every
// force-like sum.
template <int G, class D, class Visit>
HWY_INLINE void for_each_pair_vector_of_group(D d, const KernelVectors<D>& k, const GridGeometry& g,
                                              const CellRanges& cells, const float* x,
                                              const float* y, const float* z, const float* px,
                                              const float* py, const float* pz, float r2_min,
                                              Visit&& visit) {
    for_each_near_vector_of_group<G>(d, k, g, cells, x, y, z, px, py, pz,
                                     pair_visit<G>(d, r2_min, visit));
}

// One candidate vector's gradients: weight grad W(p - x_j) in the lanes of `near` not closer
// than r2_min (`pair`; no direction closer), zero elsewhere; and the kernel's value there,
// from the same 1 / r, one reciprocal square root per vector instead of two. Where
// r^2 >= r2_min that r is the one Kernels::density takes, and at r = 0 (the particle itself)
// both give 0: the same densities to the bit.
template <class Kernels, class D, class M, class V = hn::Vec<D>>
struct PairGradient {
    M pair;
    V gx, gy, gz;
    V inv_r;
    HWY_INLINE PairGradient(D d, const KernelVectors<D>& k, M near, V vmin, V weight, V dx, V dy,
                            V dz, V r2)
        : pair(hn::And(near, hn::Ge(r2, vmin))) {
        const V safe_r2 = hn::Max(r2, vmin);
        inv_r = reciprocal_sqrt(d, safe_r2);
        const V grad = hn::IfThenElseZero(
            pair, hn::Mul(weight, Kernels::grad_over_r(k, hn::Mul(safe_r2, inv_r), inv_r)));
        gx = hn::Mul(grad, dx), gy = hn::Mul(grad, dy), gz = hn::Mul(grad, dz);
    }
    // W(r) in the lanes of `near`, zero elsewhere.
    HWY_INLINE V density(const KernelVectors<D>& k, M near, V r2) const {
        return hn::IfThenElseZero(near, Kernels::density_at(k, hn::Mul(r2, inv_r), r2));
    }
};

// Symmetric sums visit each pair of the fluid once, from its lower index. For a group
// [i0, i0 + G) of one query cell that is its candidates above i0 + q for particle q. In the
// cell-sorted order the cells before the group's come first, so those are the runs trimmed to
// start after i0. candidate(start, lanes) for each vector from start, in order, with lanes[q]
// the lanes that hold candidates for particle q: never a lane at or below q's index, so every
// pair is visited once.
template <int G, class D, class Candidate>
HWY_INLINE void for_each_forward_candidate_of_group(D d, const NeighbourRuns& runs, size_t i0,
                                                    Candidate&& candidate) {
    using M = hn::Mask<D>;
    const ptrdiff_t n = ptrdiff_t(hn::Lanes(d)), first_index = ptrdiff_t(runs.first_index);
    // The runs from i0 + 1 on. In the group's own run (the one holding i0) particle q takes
    // only the lanes above i0 + q: that drops the group's pairs among itself already visited.
    const ptrdiff_t first = ptrdiff_t(i0), after = first + G;
    for (int r = 0; r < runs.count; ++r) {
        const ptrdiff_t begin = ptrdiff_t(runs.begin[r]), end = ptrdiff_t(runs.end[r]);
        if (end <= first + 1) continue;
        const bool own = begin <= first;
        for (ptrdiff_t j = std::max(begin, first + 1); j < end; j += n) {
            const ptrdiff_t start = j + n <= end ? j : last_vector_start(end, n, first_index);
            const size_t stop = std::min(size_t(end - start), size_t(n));
            M lanes[G];
            if (own && j < after) {
                for (int q = 0; q < G; ++q) {
                    const ptrdiff_t from = std::max(first + q + 1, j) - start;
                    lanes[q] =
                        hn::AndNot(hn::FirstN(d, size_t(std::min(from, n))), hn::FirstN(d, stop));
                }
            } else {
                const M lane = hn::AndNot(hn::FirstN(d, size_t(j - start)), hn::FirstN(d, stop));
                for (int q = 0; q < G; ++q) lanes[q] = lane;
            }
            candidate(start, lanes);
        }
    }
}

// How many candidate vectors for_each_forward_candidate_of_group calls back for.
template <class D>
HWY_INLINE size_t forward_candidate_count(D d, const NeighbourRuns& runs, size_t i0) {
    const size_t n = hn::Lanes(d);
    size_t count = 0;
    for (int r = 0; r < runs.count; ++r) {
        const size_t begin = std::max<size_t>(runs.begin[r], i0 + 1), end = runs.end[r];
        if (end > begin) count += (end - begin + n - 1) / n;
    }
    return count;
}

// The group's particles whose masks (near[q]: the neighbours within h, or the pairs) hold a
// lane of a candidate vector: bit q for particle q (what PairVisitLog records).
template <int G, class D>
HWY_INLINE unsigned holding_particles(D d, const hn::Mask<D>* near) {
    unsigned holding = 0;
    for (int q = 0; q < G; ++q) holding |= hn::AllFalse(d, near[q]) ? 0u : 1u << q;
    return holding;
}

// visit(j, near, dx, dy, dz, r2) as in for_each_near_vector_of_group, over the forward
// candidates of the group [i0, i0 + G) (for_each_forward_candidate_of_group). With `log`, one
// byte per candidate vector is written there (holding_particles: 0 for a vector without
// pairs), and log is moved past them.
template <int G, class D, class Visit>
HWY_INLINE void for_each_forward_near_vector_of_group(
    D d, const KernelVectors<D>& k, const GridGeometry& g, const CellRanges& cells, const float* x,
    const float* y, const float* z, size_t i0, Visit&& visit, PairVisitLog::Column* log = nullptr) {
    using V = hn::Vec<D>;
    using M = hn::Mask<D>;
    V vx[G], vy[G], vz[G];
    for (int q = 0; q < G; ++q)
        vx[q] = hn::Set(d, x[i0 + q]), vy[q] = hn::Set(d, y[i0 + q]), vz[q] = hn::Set(d, z[i0 + q]);
    const NeighbourRuns runs = neighbour_runs(g, cells, x[i0], y[i0], z[i0]);
    uint8_t* out = log ? log->room(forward_candidate_count(d, runs, i0)) : nullptr;
    uint8_t* const out_begin = out;
    for_each_forward_candidate_of_group<G>(
        d, runs, i0, [&](ptrdiff_t start, const M* lanes) BUOY_LAMBDA_INLINE {
            const V xj = hn::LoadU(d, x + start), yj = hn::LoadU(d, y + start),
                    zj = hn::LoadU(d, z + start);
            V dx[G], dy[G], dz[G], r2[G];
            M near[G];
            for (int q = 0; q < G; ++q) {
                dx[q] = hn::Sub(vx[q], xj), dy[q] = hn::Sub(vy[q], yj), dz[q] = hn::Sub(vz[q], zj);
                r2[q] = squared_norm(dx[q], dy[q], dz[q]);
                near[q] = hn::And(lanes[q], hn::Lt(r2[q], k.h2));
            }
            if (out) {
                const unsigned holding = holding_particles<G>(d, near);
                *out++ = uint8_t(holding);
                if (holding == 0) return;
            } else {
                M any = near[0];
                for (int q = 1; q < G; ++q) any = hn::Or(any, near[q]);
                if (hn::AllFalse(d, any)) return;
            }
            visit(start, near, dx, dy, dz, r2);
        });
    if (log) log->used += size_t(out - out_begin);
}

// The same candidate vectors replayed from a log that for_each_forward_near_vector_of_group
// wrote for the same group and positions: visit(j, holding, lanes, xj, yj, zj) for those that
// hold a neighbour of any particle of the group (holding: bit q for particle q; lanes as in
// for_each_forward_candidate_of_group; x_j loaded), the others skipped unloaded. `log` is moved
// past the group's bytes.
template <int G, class D, class Visit>
HWY_INLINE void for_each_logged_forward_vector_of_group(D d, const GridGeometry& g,
                                                        const CellRanges& cells, const float* x,
                                                        const float* y, const float* z, size_t i0,
                                                        const uint8_t*& log, Visit&& visit) {
    using M = hn::Mask<D>;
    const NeighbourRuns runs = neighbour_runs(g, cells, x[i0], y[i0], z[i0]);
    const uint8_t* in = log;
    for_each_forward_candidate_of_group<G>(
        d, runs, i0, [&](ptrdiff_t start, const M* lanes) BUOY_LAMBDA_INLINE {
            const unsigned holding = *in++;
            if (holding == 0) return;
            visit(start, holding, lanes, hn::LoadU(d, x + start), hn::LoadU(d, y + start),
                  hn::LoadU(d, z + start));
        });
    log = in;
}

// A vector of the set at p + j with only the lanes of m read (the others 0): lanes outside a
// pair may belong to particles that another thread updates meanwhile. The targets without
// masked loads (SSE4 and below) read them and drop them.
template <class D>
HWY_INLINE hn::Vec<D> load_lanes(D d, hn::Mask<D> m, const float* p) {
#if HWY_TARGET <= HWY_AVX2
    if constexpr (hn::MaxLanes(D()) >= 8) return hn::MaskedLoad(m, d, p);
#endif
    return hn::IfThenElseZero(m, hn::LoadU(d, p));
}

// sum[j + l] += v[l] in the lanes of m, the other lanes left as they are. Where the whole
// vector lies in the range that this thread alone writes (`owned`), it is loaded and stored
// whole: AVX2's masked store (vmaskmovps) costs about 30 cycles on AMD Zen 3 against 12 for a
// load, blend and store (a microbenchmark of the pattern, store to load), and the pair passes
// make one per candidate vector and sum. The stored values are the same either way. AVX-512
// stores by a mask register at full speed, and keeps the masked store everywhere.
template <class D>
HWY_INLINE void add_to_lanes(D d, hn::Mask<D> m, hn::Vec<D> v, float* sum, ptrdiff_t j,
                             const OwnedRange& owned) {
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4
    if constexpr (hn::MaxLanes(D()) >= 4) {
        if (owned.holds(j, hn::Lanes(d))) {
            const hn::Vec<D> old = hn::LoadU(d, sum + j);
            hn::StoreU(hn::IfThenElse(m, hn::Add(old, v), old), d, sum + j);
            return;
        }
    }
#else
    (void)owned;
#endif
    hn::BlendedStore(hn::Add(load_lanes(d, m, sum + j), v), m, d, sum + j);
}

// Calls f(d) with full vectors when the set holds at least one, else with one lane.
template <class F>
HWY_INLINE void with_lanes_for(size_t set_size, F&& f) {
    const hn::ScalableTag<float> d;
    if (set_size >= hn::Lanes(d))
        f(d);
    else
        f(hn::CappedTag<float, 1>());
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#endif  // include guard toggle
