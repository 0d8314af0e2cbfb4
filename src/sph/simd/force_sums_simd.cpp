// SIMD force sums of WCSPH (pressure, viscosity, surface tension, the walls' and bodies'
// shares, gravity), compiled once per Highway target (foreach_target.h re-includes this file)
// and dispatched at run time to the best one the CPU has. The formulas, and the papers they
// come from, are those of the scalar reference in sph/wcsph_stages.cpp; here each
// instruction handles Lanes(d) candidate neighbours of one particle at once, over the 9
// contiguous index runs of the cell-sorted arrays around it (grid.hpp): plain contiguous
// loads, no gather (sph/simd/simd_kernels-inl.h). The density sums are in
// density_sums_simd.cpp.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/force_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/scratch_arrays.hpp"
#include "sph/simd/simd_dispatch.hpp"
#include "sph/simd/simd_kernels-inl.h"

#ifndef BUOY_PAIR_FORCE_SUMS  // once, not per target
#define BUOY_PAIR_FORCE_SUMS
namespace buoy {

// Per-particle accumulators of the symmetric fluid force sums: acceleration, and the colour
// field's gradient and Laplacian (null without surface tension); the walls' and bodies'
// accelerations where they are summed apart (null where they add into ax, ay, az); and, in a
// column's own copy, the range of them that its thread alone writes (add_to_lanes).
struct PairForceSums {
    float *ax, *ay, *az;
    float *nx = nullptr, *ny = nullptr, *nz = nullptr, *lap = nullptr;
    float *boundary_ax = nullptr, *boundary_ay = nullptr, *boundary_az = nullptr;
    // The bodies' pass: each body particle's share of the fluid's force on its body.
    float *body_fx = nullptr, *body_fy = nullptr, *body_fz = nullptr;
    OwnedRange owned = {};
};

}  // namespace buoy
#endif

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
// Everything the force sums of one particle i need about i.
struct ForceParticle {
    float x, y, z, vx, vy, vz;
    float rho;
    float p_over_rho2;
    float alpha;  // Morris & Monaghan's alpha_i (0 without the switch)
};

// Per-pair constants of the force sums (see accelerate() in wcsph_stages.cpp for each term).
struct ForceConstants {
    float m, mu, rho0;
    float alpha_hc2;     // artificial viscosity 2 alpha h_s c, with h_s = h / 2; h_s c with `alpha`
    const float* alpha;  // Morris & Monaghan's alpha per particle, or null (a constant alpha)
    float eps_h2;        // 0.01 h^2
    float r2_min;        // pairs closer than this have no direction and are skipped
    bool artificial, tension, wall_no_slip, body_no_slip;
};

// One particle's accumulated sums: acceleration (pressure + viscosity) and the colour field's
// gradient and Laplacian (surface tension), each one float per lane.
template <class D>
struct ForceSums {
    using V = hn::Vec<D>;
    V ax, ay, az, nx, ny, nz, lap;
    void clear(D d) { ax = ay = az = nx = ny = nz = lap = hn::Zero(d); }
};

// A group's particles, positions as separate arrays (what the group loops take).
template <int G>
struct ForceGroup {
    ForceParticle p[G];
    float x[G], y[G], z[G];
};

ForceConstants force_constants(const NeighbourSets& sets, const FluidParams& params,
                               const FluidState& fluid) {
    const KernelConstants& k = params.kernel;
    ForceConstants c;
    c.m = fluid.mass;
    c.mu = params.viscosity;
    c.rho0 = params.rest_density;
    // With the switch, each pair's 2 alpha_ij h_s c = (alpha_i + alpha_j) h_s c
    // (sph/viscosity_switch.hpp).
    c.alpha = sets.artificial_alpha;
    c.alpha_hc2 = (c.alpha ? 0.5f : params.artificial_viscosity) * k.h * params.speed_of_sound;
    c.artificial = c.alpha || c.alpha_hc2 > 0.0f;
    c.eps_h2 = 0.01f * k.h2;
    c.r2_min = 1e-12f * k.h2;
    c.tension = params.muller_tension();
    c.wall_no_slip = params.no_slip;
    c.body_no_slip = sets.body_no_slip;
    return c;
}

// The largest cell group of the force sums: with surface tension a particle has 7 sums, not
// 3, and groups of 2 keep them in registers.
constexpr size_t force_group_limit(bool tension) {
    return tension ? std::min<size_t>(2, kMaxGroup) : kMaxGroup;
}

// A group of G particles of one query cell from `first`, as the force sums take it.
template <int G>
ForceGroup<G> force_group(const FluidState& fluid, const float* alpha, size_t first) {
    ForceGroup<G> group;
    for (int q = 0; q < G; ++q) {
        const size_t i = first + size_t(q);
        ForceParticle& pi = group.p[q];
        pi.x = group.x[q] = fluid.x[i], pi.y = group.y[q] = fluid.y[i];
        pi.z = group.z[q] = fluid.z[i];
        pi.vx = fluid.vx[i], pi.vy = fluid.vy[i], pi.vz = fluid.vz[i];
        pi.rho = fluid.density[i];
        pi.p_over_rho2 = fluid.pressure[i] / (pi.rho * pi.rho);
        pi.alpha = alpha ? alpha[i] : 0.0f;
    }
    return group;
}

// The fluid pairs of one group [i0, i0 + G) with the fluid above it, each pair once: pressure,
// viscosity, artificial viscosity and, with Tension (c.tension), the colour field. All three
// accelerations are antisymmetric for equal masses (a_j gets -F_ij), the colour field's terms
// swap the neighbour's volume m / rho for the particle's own. Tension is a template argument
// so that without it the colour field's four sums per particle hold no registers. With `log`
// (a cursor into the density pass's PairVisitLog column) the walk is that log's replay, and
// the cursor is moved past the group's bytes.
template <class Kernels, int G, bool Tension>
HWY_INLINE void add_fluid_pair_forces(const NeighbourSets& sets, const KernelConstants& kc,
                                      const ForceConstants& c, const FluidState& fluid, size_t i0,
                                      const ForceGroup<G>& group, const PairForceSums& out,
                                      const uint8_t** log) {
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const float* vx = fluid.vx.data();
    const float* vy = fluid.vy.data();
    const float* vz = fluid.vz.data();
    const float* rho = fluid.density.data();
    const float* p = fluid.pressure.data();
    with_lanes_for(fluid.size(), [&](auto d) {
        using V = hn::Vec<decltype(d)>;
        using M = hn::Mask<decltype(d)>;
        const KernelVectors<decltype(d)> k(d, kc);
        V vxi[G], vyi[G], vzi[G], rhoi[G], pi_over_rho2[G], visc_i[G], volume_i[G], alphai[G];
        for (int q = 0; q < G; ++q) {
            const ForceParticle& pi = group.p[q];
            vxi[q] = hn::Set(d, pi.vx), vyi[q] = hn::Set(d, pi.vy), vzi[q] = hn::Set(d, pi.vz);
            rhoi[q] = hn::Set(d, pi.rho);
            pi_over_rho2[q] = hn::Set(d, pi.p_over_rho2);
            visc_i[q] = hn::Set(d, c.m * c.mu * kc.visc_lap / pi.rho);  // times (h - r)/rho_j
            volume_i[q] = hn::Set(d, c.m / pi.rho);
            alphai[q] = hn::Set(d, pi.alpha);
        }
        const V minus_m = hn::Set(d, -c.m);
        const V m_alpha_hc2 = hn::Set(d, c.m * c.alpha_hc2);
        const V eps_h2 = hn::Set(d, c.eps_h2);
        const V m = hn::Set(d, c.m);
        const V three_h2 = hn::Set(d, 3.0f * kc.h2), seven = hn::Set(d, 7.0f);
        ForceSums<decltype(d)> s[G];
        for (int q = 0; q < G; ++q) s[q].clear(d);
        const V vmin = hn::Set(d, c.r2_min);
        // What the pairs of one candidate vector need of its particles j, loaded once for the
        // group.
        struct Neighbours {
            V rhoj, inv_rhoj, pj_over_rho2, vxj, vyj, vzj, alphaj;
        };
        auto load_neighbours = [&](ptrdiff_t j) BUOY_LAMBDA_INLINE {
            Neighbours nj;
            nj.rhoj = hn::LoadU(d, rho + j);
            nj.inv_rhoj = reciprocal(d, nj.rhoj);
            nj.pj_over_rho2 = hn::Mul(hn::LoadU(d, p + j), hn::Mul(nj.inv_rhoj, nj.inv_rhoj));
            nj.vxj = hn::LoadU(d, vx + j), nj.vyj = hn::LoadU(d, vy + j);
            nj.vzj = hn::LoadU(d, vz + j);
            nj.alphaj = c.alpha ? hn::LoadU(d, c.alpha + j) : hn::Zero(d);
            return nj;
        };
        // Particle q's pairs in the vector at j (the lanes of `pair`; (dxq, dyq, dzq) = x_q -
        // x_j): its terms into s[q] and the neighbours' shares into sj.
        auto add_pair_terms = [&](int q, const Neighbours& nj, M pair, V dxq, V dyq, V dzq, V r2q,
                                  ForceSums<decltype(d)>& sj) BUOY_LAMBDA_INLINE {
            const V safe_r2 = hn::Max(r2q, vmin);  // the same in the lanes of `pair`
            const V inv_r = reciprocal_sqrt(d, safe_r2);
            const V r = hn::Mul(safe_r2, inv_r);
            const V grad = Kernels::grad_over_r(k, r, inv_r);
            // Pressure: a_i -= m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij.
            V f = hn::Mul(minus_m, hn::Mul(hn::Add(pi_over_rho2[q], nj.pj_over_rho2), grad));
            const V dvx = hn::Sub(vxi[q], nj.vxj);
            const V dvy = hn::Sub(vyi[q], nj.vyj);
            const V dvz = hn::Sub(vzi[q], nj.vzj);
            // Artificial viscosity between approaching particles: a_i -= m Pi_ij grad W_ij.
            if (c.artificial) {
                const V approach = hn::MulAdd(dvx, dxq, hn::MulAdd(dvy, dyq, hn::Mul(dvz, dzq)));
                const V coefficient =
                    c.alpha ? hn::Mul(m_alpha_hc2, hn::Add(alphai[q], nj.alphaj)) : m_alpha_hc2;
                const V fa = hn::Mul(
                    hn::Mul(hn::Mul(coefficient, approach), grad),
                    reciprocal(d, hn::Mul(hn::Add(rhoi[q], nj.rhoj), hn::Add(r2q, eps_h2))));
                f = hn::Add(f, hn::IfThenElseZero(hn::Lt(approach, k.zero), fa));
            }
            f = hn::IfThenElseZero(pair, f);
            // Viscosity: a_i += m mu / (rho_i rho_j) (u_j - u_i) lap W_ij.
            const V fv =
                hn::IfThenElseZero(pair, hn::Mul(visc_i[q], hn::Mul(hn::Sub(k.h, r), nj.inv_rhoj)));
            const V fx = hn::NegMulAdd(fv, dvx, hn::Mul(f, dxq));
            const V fy = hn::NegMulAdd(fv, dvy, hn::Mul(f, dyq));
            const V fz = hn::NegMulAdd(fv, dvz, hn::Mul(f, dzq));
            s[q].ax = hn::Add(s[q].ax, fx), sj.ax = hn::Sub(sj.ax, fx);
            s[q].ay = hn::Add(s[q].ay, fy), sj.ay = hn::Sub(sj.ay, fy);
            s[q].az = hn::Add(s[q].az, fz), sj.az = hn::Sub(sj.az, fz);
            if constexpr (Tension) {
                // grad c_i += m/rho_j grad W_ij, grad c_j += m/rho_i grad W_ji = -(...).
                const V vj = hn::IfThenElseZero(pair, hn::Mul(m, nj.inv_rhoj));
                const V vi = hn::IfThenElseZero(pair, volume_i[q]);
                const V dd = hn::Sub(k.h2, r2q);
                const V gw = hn::Mul(k.poly6_grad, hn::Mul(dd, dd));
                const V gi = hn::Mul(vj, gw), gj = hn::Mul(vi, gw);
                s[q].nx = hn::MulAdd(gi, dxq, s[q].nx), sj.nx = hn::NegMulAdd(gj, dxq, sj.nx);
                s[q].ny = hn::MulAdd(gi, dyq, s[q].ny), sj.ny = hn::NegMulAdd(gj, dyq, sj.ny);
                s[q].nz = hn::MulAdd(gi, dzq, s[q].nz), sj.nz = hn::NegMulAdd(gj, dzq, sj.nz);
                const V lap =
                    hn::Mul(hn::Mul(k.poly6_grad, dd), hn::NegMulAdd(seven, r2q, three_h2));
                s[q].lap = hn::MulAdd(vj, lap, s[q].lap), sj.lap = hn::MulAdd(vi, lap, sj.lap);
            }
        };
        auto add_neighbour_shares = [&](ptrdiff_t j, M any, const ForceSums<decltype(d)>& sj)
                                        BUOY_LAMBDA_INLINE {
                                            add_to_lanes(d, any, sj.ax, out.ax, j, out.owned);
                                            add_to_lanes(d, any, sj.ay, out.ay, j, out.owned);
                                            add_to_lanes(d, any, sj.az, out.az, j, out.owned);
                                            if constexpr (Tension) {
                                                add_to_lanes(d, any, sj.nx, out.nx, j, out.owned);
                                                add_to_lanes(d, any, sj.ny, out.ny, j, out.owned);
                                                add_to_lanes(d, any, sj.nz, out.nz, j, out.owned);
                                                add_to_lanes(d, any, sj.lap, out.lap, j, out.owned);
                                            }
                                        };
        // Only the group's particles with a pair in a vector get its terms: of a group of 4,
        // 2.1 on average in seed20k. The others' terms are all zero, and adding zero changes
        // no sum, so the sums are those of visiting every particle.
        if (log) {
            // The density pass's walk replayed: the distances only where there are pairs.
            for_each_logged_forward_vector_of_group<G>(
                d, sets.grid, sets.fluid_cells, x, y, z, i0, *log,
                [&](ptrdiff_t j, unsigned holding, const M* lanes, V xj, V yj, V zj)
                    BUOY_LAMBDA_INLINE {
                        const Neighbours nj = load_neighbours(j);
                        ForceSums<decltype(d)> sj;  // the neighbours' shares
                        sj.clear(d);
                        M any = hn::FirstN(d, 0);
                        for (; holding != 0; holding &= holding - 1) {
                            const int q = __builtin_ctz(holding);
                            const V dxq = hn::Sub(hn::Set(d, group.x[q]), xj);
                            const V dyq = hn::Sub(hn::Set(d, group.y[q]), yj);
                            const V dzq = hn::Sub(hn::Set(d, group.z[q]), zj);
                            const V r2q = squared_norm(dxq, dyq, dzq);
                            const M near = hn::And(lanes[q], hn::Lt(r2q, k.h2));
                            const M pair = hn::And(near, hn::Ge(r2q, vmin));
                            any = hn::Or(any, pair);
                            add_pair_terms(q, nj, pair, dxq, dyq, dzq, r2q, sj);
                        }
                        add_neighbour_shares(j, any, sj);
                    });
        } else {
            for_each_forward_near_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, x, y, z, i0,
                [&](ptrdiff_t j, const M* near, const V* dx, const V* dy, const V* dz, const V* r2)
                    BUOY_LAMBDA_INLINE {
                        const Neighbours nj = load_neighbours(j);
                        ForceSums<decltype(d)> sj;  // the neighbours' shares
                        sj.clear(d);
                        M pair[G];
                        for (int q = 0; q < G; ++q) pair[q] = hn::And(near[q], hn::Ge(r2[q], vmin));
                        unsigned holding = holding_particles<G>(d, pair);
                        M any = pair[0];
                        for (int q = 1; q < G; ++q) any = hn::Or(any, pair[q]);
                        for (; holding != 0; holding &= holding - 1) {
                            const int q = __builtin_ctz(holding);
                            add_pair_terms(q, nj, pair[q], dx[q], dy[q], dz[q], r2[q], sj);
                        }
                        add_neighbour_shares(j, any, sj);
                    });
        }
        for (int q = 0; q < G; ++q) {
            const size_t i = i0 + size_t(q);
            out.ax[i] += hn::GetLane(hn::SumOfLanes(d, s[q].ax));
            out.ay[i] += hn::GetLane(hn::SumOfLanes(d, s[q].ay));
            out.az[i] += hn::GetLane(hn::SumOfLanes(d, s[q].az));
            if constexpr (Tension) {
                out.nx[i] += hn::GetLane(hn::SumOfLanes(d, s[q].nx));
                out.ny[i] += hn::GetLane(hn::SumOfLanes(d, s[q].ny));
                out.nz[i] += hn::GetLane(hn::SumOfLanes(d, s[q].nz));
                out.lap[i] += hn::GetLane(hn::SumOfLanes(d, s[q].lap));
            }
        }
    });
}

// The fluid pairs of the x-column [begin, end) (particle_blocks.hpp), each once; with `log`,
// the column's walk as the density pass recorded it (PairVisitLog: its groups are these but
// for surface tension's smaller ones, which never take a log).
template <class Kernels>
void pair_forces_column(const NeighbourSets& sets, const FluidParams& params,
                        const FluidState& fluid, const PairForceSums& out, size_t begin, size_t end,
                        const PairVisitLog::Column* log) {
    const ForceConstants c = force_constants(sets, params, fluid);
    auto pairs = [&](auto tension) {
        constexpr bool Tension = decltype(tension)::value;
        constexpr size_t MaxGroup = force_group_limit(Tension);
        const uint8_t* cursor = log ? log->bytes.data() : nullptr;
        const uint8_t** replay = Tension || !log ? nullptr : &cursor;
        for_each_cell_group<MaxGroup>(sets.grid, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                                      begin, end, MaxGroup, [&](size_t first, auto size) {
                                          constexpr int G = decltype(size)::value;
                                          add_fluid_pair_forces<Kernels, G, Tension>(
                                              sets, params.kernel, c, fluid, first,
                                              force_group<G>(fluid, c.alpha, first), out, replay);
                                      });
        // The walk replayed every byte the density pass wrote for this column, no more.
        assert(!replay || size_t(cursor - log->bytes.data()) == log->used);
    };
    if (c.tension)
        pairs(std::true_type{});
    else
        pairs(std::false_type{});
}

void PairForcesColumn(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                      const PairForceSums& out, size_t begin, size_t end,
                      const PairVisitLog::Column* log) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        pair_forces_column<decltype(kernels)>(sets, params, fluid, out, begin, end, log);
    });
}

// The boundary particles (walls, or bodies with their surface velocities u_b) of the x-column
// [begin, end) with their fluid neighbours: each fluid-boundary pair's acceleration added to
// the fluid particle's sums in `out`, the symmetric pressure term with the boundary's own
// density and pressure (boundary_terms.hpp) when `pressure`, the no-slip viscous term when
// no_slip:
//   a_j += -psi_b (p_j/rho_j^2 + p_b/rho_b^2) grad W_jb
//          - psi_b mu / (rho_j rho0) lap W_jb (u_j - u_b).
// From the boundary's side the pairs fill the candidate vectors better: a fluid group next to
// a wall walks the runs of both wall layers and of the walls beside it, a wall group the
// fluid's runs next to it, and walls far from the fluid walk nothing.
// With Reactions (the bodies' particles under pressure coupling) each boundary particle also
// gets the opposite of what it adds to its fluid neighbours, m times (out.body_fx, ...):
// the fluid's force on it, pair by pair the same terms (Newton's third law to the rounding).
template <class Kernels, bool Reactions = false>
void boundary_forces_column(const NeighbourSets& sets, const FluidParams& params, bool pressure,
                            bool no_slip, const BoundaryParticles& set, const float* ux,
                            const float* uy, const float* uz, const FluidState& fluid,
                            const PairForceSums& out, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const ForceConstants c = force_constants(sets, params, fluid);
    const float *tx = set.x.data(), *ty = set.y.data(), *tz = set.z.data();
    const float* rho = fluid.density.data();
    const float* p = fluid.pressure.data();
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    for_each_cell_group(sets.grid, tx, ty, tz, begin, end, kMaxGroup, [&](size_t b, auto size) {
        constexpr int G = decltype(size)::value;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            using M = hn::Mask<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V psib[G], pb_over_rho2[G], ubx[G], uby[G], ubz[G];
            for (int q = 0; q < G; ++q) {
                const size_t w = b + size_t(q);
                psib[q] = hn::Set(d, set.psi[w]);
                pb_over_rho2[q] = hn::Set(
                    d, pressure ? set.pressure[w] / (set.density[w] * set.density[w]) : 0.0f);
                ubx[q] = hn::Set(d, ux ? ux[w] : 0.0f), uby[q] = hn::Set(d, uy ? uy[w] : 0.0f);
                ubz[q] = hn::Set(d, uz ? uz[w] : 0.0f);
            }
            const V visc = hn::Set(d, c.mu / c.rho0 * kc.visc_lap);  // times psi (h - r) / rho_j
            // Reactions: per boundary particle, the sum of what it adds to its neighbours.
            V rx[G], ry[G], rz[G];
            if constexpr (Reactions)
                for (int q = 0; q < G; ++q) rx[q] = ry[q] = rz[q] = k.zero;
            for_each_pair_vector_of_group<G>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                tx + b, ty + b, tz + b, c.r2_min,
                [&](ptrdiff_t j, const M* pair, const V* dx, const V* dy, const V* dz, const V*,
                    const V* r, const V* inv_r) BUOY_LAMBDA_INLINE {
                    // (dx, dy, dz) = x_b - x_j = -(x_j - x_b): the pressure term is
                    // a_j += psi_b (p_j/rho_j^2 + p_b/rho_b^2) (W'(r) / r) (x_b - x_j).
                    const V inv_rhoj = reciprocal(d, hn::LoadU(d, rho + j));
                    V pj_over_rho2 = k.zero;
                    if (pressure)
                        pj_over_rho2 = hn::Mul(hn::LoadU(d, p + j), hn::Mul(inv_rhoj, inv_rhoj));
                    V ax = k.zero, ay = k.zero, az = k.zero;
                    // sum_b psi_b (h - r) and sum_b psi_b (h - r) u_b of the no-slip term
                    V viscous = k.zero, vux = k.zero, vuy = k.zero, vuz = k.zero;
                    M any = pair[0];
                    for (int q = 0; q < G; ++q) {
                        if (q > 0) any = hn::Or(any, pair[q]);
                        if (pressure) {
                            const V f = hn::IfThenElseZero(
                                pair[q],
                                hn::Mul(psib[q], hn::Mul(hn::Add(pj_over_rho2, pb_over_rho2[q]),
                                                         Kernels::grad_over_r(k, r[q], inv_r[q]))));
                            ax = hn::MulAdd(f, dx[q], ax);
                            ay = hn::MulAdd(f, dy[q], ay);
                            az = hn::MulAdd(f, dz[q], az);
                            if constexpr (Reactions) {
                                rx[q] = hn::MulAdd(f, dx[q], rx[q]);
                                ry[q] = hn::MulAdd(f, dy[q], ry[q]);
                                rz[q] = hn::MulAdd(f, dz[q], rz[q]);
                            }
                        }
                        if (no_slip) {
                            const V w =
                                hn::IfThenElseZero(pair[q], hn::Mul(psib[q], hn::Sub(k.h, r[q])));
                            viscous = hn::Add(viscous, w);
                            if (ux) {
                                vux = hn::MulAdd(w, ubx[q], vux);
                                vuy = hn::MulAdd(w, uby[q], vuy);
                                vuz = hn::MulAdd(w, ubz[q], vuz);
                            }
                            if constexpr (Reactions) {
                                // -mu lap / (rho_j rho0) psi_b (h - r) (u_j - u_b), this pair's
                                const V fw = hn::Mul(hn::Mul(visc, inv_rhoj), w);
                                rx[q] =
                                    hn::NegMulAdd(fw, hn::Sub(hn::LoadU(d, vx + j), ubx[q]), rx[q]);
                                ry[q] =
                                    hn::NegMulAdd(fw, hn::Sub(hn::LoadU(d, vy + j), uby[q]), ry[q]);
                                rz[q] =
                                    hn::NegMulAdd(fw, hn::Sub(hn::LoadU(d, vz + j), ubz[q]), rz[q]);
                            }
                        }
                    }
                    if (no_slip) {
                        // a_j -= mu lap / (rho_j rho0) sum_b psi_b (h - r) (u_j - u_b)
                        const V fv = hn::Mul(visc, inv_rhoj);
                        ax = hn::NegMulAdd(fv, hn::MulSub(viscous, hn::LoadU(d, vx + j), vux), ax);
                        ay = hn::NegMulAdd(fv, hn::MulSub(viscous, hn::LoadU(d, vy + j), vuy), ay);
                        az = hn::NegMulAdd(fv, hn::MulSub(viscous, hn::LoadU(d, vz + j), vuz), az);
                    }
                    add_to_lanes(d, any, ax, out.ax, j, out.owned);
                    add_to_lanes(d, any, ay, out.ay, j, out.owned);
                    add_to_lanes(d, any, az, out.az, j, out.owned);
                });
            if constexpr (Reactions) {
                const float minus_m = -fluid.mass;
                for (int q = 0; q < G; ++q) {
                    const size_t w = b + size_t(q);
                    out.body_fx[w] = minus_m * hn::GetLane(hn::SumOfLanes(d, rx[q]));
                    out.body_fy[w] = minus_m * hn::GetLane(hn::SumOfLanes(d, ry[q]));
                    out.body_fz[w] = minus_m * hn::GetLane(hn::SumOfLanes(d, rz[q]));
                }
            }
        });
    });
}

// boundary_forces_column over the walls (bodies false) or the bodies' particles.
void BoundaryForcesColumn(const NeighbourSets& sets, const FluidParams& params, bool pressure,
                          bool bodies, const FluidState& fluid, const PairForceSums& out,
                          size_t begin, size_t end) {
    const ForceConstants c = force_constants(sets, params, fluid);
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        using Kernels = decltype(kernels);
        if (bodies) {
            const BodyBoundary& body = *sets.bodies;
            if (out.body_fx)
                boundary_forces_column<Kernels, true>(
                    sets, params, pressure, c.body_no_slip, body.particles, body.vx.data(),
                    body.vy.data(), body.vz.data(), fluid, out, begin, end);
            else
                boundary_forces_column<Kernels>(sets, params, pressure, c.body_no_slip,
                                                body.particles, body.vx.data(), body.vy.data(),
                                                body.vz.data(), fluid, out, begin, end);
        } else {
            boundary_forces_column<Kernels>(sets, params, pressure, c.wall_no_slip, sets.boundary,
                                            nullptr, nullptr, nullptr, fluid, out, begin, end);
        }
    });
}

// Surface tension and gravity added to the fluid pairs' and the boundary's sums (`sums`) for
// the particles [begin, end); the result in fluid.ax, ay, az.
template <class Kernels>
void accelerate_block(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                      const PairForceSums& sums, size_t begin, size_t end) {
    const KernelConstants& k = params.kernel;
    const ForceConstants c = force_constants(sets, params, fluid);
    const float sigma = params.surface_tension;
    const float threshold2 = params.surface_threshold * params.surface_threshold;
    const size_t max_group = force_group_limit(c.tension);
    const bool apart = sums.boundary_ax != nullptr;
    if (!c.tension) {  // gravity alone
        if (apart)
            for (size_t i = begin; i < end; ++i) {
                fluid.ax[i] = sums.ax[i] + sums.boundary_ax[i] + params.gravity.x;
                fluid.ay[i] = sums.ay[i] + sums.boundary_ay[i] + params.gravity.y;
                fluid.az[i] = sums.az[i] + sums.boundary_az[i] + params.gravity.z;
            }
        else
            for (size_t i = begin; i < end; ++i) {
                fluid.ax[i] = sums.ax[i] + params.gravity.x;
                fluid.ay[i] = sums.ay[i] + params.gravity.y;
                fluid.az[i] = sums.az[i] + params.gravity.z;
            }
        return;
    }
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    for_each_cell_group(sets.grid, x, y, z, begin, end, max_group, [&](size_t first, auto size) {
        constexpr int G = decltype(size)::value;
        const ForceGroup<G> group = force_group<G>(fluid, c.alpha, first);
        // ax, ay, az, colour gradient nx, ny, nz, colour Laplacian (with i's own term).
        float s[G][7];
        for (int q = 0; q < G; ++q) {
            const size_t i = first + size_t(q);
            s[q][0] = sums.ax[i], s[q][1] = sums.ay[i], s[q][2] = sums.az[i];
            if (apart)
                s[q][0] += sums.boundary_ax[i], s[q][1] += sums.boundary_ay[i],
                    s[q][2] += sums.boundary_az[i];
            for (int n = 3; n < 7; ++n) s[q][n] = 0.0f;
            if (c.tension) {
                s[q][3] = sums.nx[i], s[q][4] = sums.ny[i], s[q][5] = sums.nz[i];
                s[q][6] = sums.lap[i] + (c.m / group.p[q].rho) * k.poly6_laplacian(0.0f);
            }
        }
        for (int q = 0; q < G; ++q) {
            const size_t i = first + size_t(q);
            const float* sq = s[q];
            float asx = 0.0f, asy = 0.0f, asz = 0.0f;
            if (c.tension) {
                // Müller et al. 2003, eq. 19: f = -sigma lap(c) n/|n| where |n| > threshold.
                const float n2 = sq[3] * sq[3] + sq[4] * sq[4] + sq[5] * sq[5];
                if (n2 > threshold2 && n2 > 0.0f) {
                    const float f = -sigma * sq[6] / (std::sqrt(n2) * group.p[q].rho);
                    asx = f * sq[3], asy = f * sq[4], asz = f * sq[5];
                }
            }
            fluid.ax[i] = sq[0] + asx + params.gravity.x;
            fluid.ay[i] = sq[1] + asy + params.gravity.y;
            fluid.az[i] = sq[2] + asz + params.gravity.z;
        }
    });
}

void AccelerateBlock(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                     const PairForceSums& sums, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        accelerate_block<decltype(kernels)>(sets, params, fluid, sums, begin, end);
    });
}

int64_t DispatchedTarget() {
    return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(PairForcesColumn);
HWY_EXPORT(BoundaryForcesColumn);
HWY_EXPORT(AccelerateBlock);
HWY_EXPORT(DispatchedTarget);

int64_t simd_dispatched_target(const SimdChoice& simd) {
    return BUOY_DISPATCH(DispatchedTarget, simd)();
}

namespace {

// Runs the `leading` column passes and those of the walls' and the bodies' shares of the
// accelerations in one schedule. The boundary particles add their shares to out's
// boundary arrays (or, where null, to ax, ay, az) in three phases of x-columns (a boundary
// particle writes into the fluid's columns beside its own, as in the walls' density pass), the
// bodies after the walls, so that every fluid particle receives them in an order fixed by the
// grid. Without pressure, free-slip boundaries add nothing.
template <class... Leading>
void run_with_boundary_forces(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, const PairForceSums& sums, bool pressure,
                              ColumnPass<Leading>... leading) {
    PairForceSums out = sums;
    if (sums.boundary_ax)
        out.ax = sums.boundary_ax, out.ay = sums.boundary_ay, out.az = sums.boundary_az;
    auto boundary = [&](bool bodies, bool follows) {
        return column_pass(
            bodies ? *sets.body_cells : sets.boundary_cells, 3,
            [&, bodies](size_t begin, size_t end, long c) {
                PairForceSums column_out = out;
                // The fluid columns beside it: where its shares go, and no other column's.
                column_out.owned = owned_columns(sets.grid, sets.fluid_cells, c - 1, c + 2);
                if (column_out.owned.empty()) {
                    if (bodies && out.body_fx)  // no fluid near: no force on these
                        for (float* f : {out.body_fx, out.body_fy, out.body_fz})
                            std::fill(f + begin, f + end, 0.0f);
                    return;
                }
                BUOY_DISPATCH(BoundaryForcesColumn, params.simd)
                (sets, params, pressure, bodies, fluid, column_out, begin, end);
            },
            follows);
    };
    const bool walls = (pressure || params.no_slip) && sets.boundary.size() > 0;
    const bool bodies = (pressure || sets.body_no_slip) && sets.has_bodies();
    for_each_column_with_boundary(sets.grid, walls, bodies, boundary, leading...);
}

}  // namespace

// The fluid pairs once each, column by column in two phases; then the walls' and the bodies'
// shares from their side (add_boundary_forces); then, per particle, surface tension and
// gravity.
void simd_accelerate(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                     bool pressure, MotionStats* motion, BodyParticleForces* onto_bodies) {
    const size_t n = fluid.size();
    const bool tension = params.muller_tension();
    const Scratch scratch(sets, n, tension ? 7 : 3);
    PairForceSums sums{fluid.ax.data(), fluid.ay.data(), fluid.az.data()};
    if (tension)
        sums.nx = scratch[3], sums.ny = scratch[4], sums.nz = scratch[5], sums.lap = scratch[6];
    // The walls and bodies sum apart, so that their passes run beside the fluid pairs'.
    sums.boundary_ax = scratch[0], sums.boundary_ay = scratch[1], sums.boundary_az = scratch[2];
    // The bodies' pass also gives the fluid's force on each body particle (with pressure:
    // then it runs wherever there are bodies).
    if (onto_bodies) onto_bodies->filled = false;
    if (onto_bodies && pressure) {
        if (sets.has_bodies())
            sums.body_fx = onto_bodies->fx, sums.body_fy = onto_bodies->fy,
            sums.body_fz = onto_bodies->fz;
        onto_bodies->filled = true;
    }
    fill_zero({sums.ax, sums.ay, sums.az, sums.nx, sums.ny, sums.nz, sums.lap, sums.boundary_ax,
               sums.boundary_ay, sums.boundary_az},
              n);
    // The density pass's record of the fluid pairs' walk, where it was taken over these very
    // particles with the same groups.
    const PairVisitLog* log = sets.visit_log;
    const bool replay = log && log->valid && !tension && log->target == params.simd.target &&
                        log->particles == n && log->positions == fluid.x.data() &&
                        log->columns.size() == size_t(sets.grid.nx);
    run_with_boundary_forces(
        sets, params, fluid, sums, pressure,
        column_pass(sets.fluid_cells, 2, [&](size_t begin, size_t end, long c) {
            PairForceSums column_sums = sums;
            column_sums.owned = owned_columns(sets.grid, sets.fluid_cells, c, c + 2);
            BUOY_DISPATCH(PairForcesColumn, params.simd)
            (sets, params, fluid, column_sums, begin, end,
             replay ? &log->columns[size_t(c)] : nullptr);
        }));
    if (replay) ++log->replays;
    // Per block, its motion's extremes (folded below: max and or, in any order).
    thread_local std::vector<MotionTally> tallies;  // the caller's, grown once
    tallies.assign(motion ? (n + kSimdBlock - 1) / kSimdBlock : 0, MotionTally{});
    MotionTally* tally = motion ? tallies.data() : nullptr;
    for_each_particle_block(n, [&](size_t begin, size_t end) {
        BUOY_DISPATCH(AccelerateBlock, params.simd)(sets, params, fluid, sums, begin, end);
        if (tally) tally_motion(fluid, begin, end, tally[begin / kSimdBlock]);
    });
    if (motion) *motion = motion_stats_of(tally, tallies.size());
}

void simd_add_boundary_forces_and_gravity(const NeighbourSets& sets, const FluidParams& params,
                                          FluidState& fluid, bool pressure) {
    if (params.muller_tension())
        throw std::logic_error(
            "simd_add_boundary_forces_and_gravity: surface tension needs "
            "the colour field's pair sums (simd_accelerate)");
    const PairForceSums sums{fluid.ax.data(), fluid.ay.data(), fluid.az.data()};
    run_with_boundary_forces(sets, params, fluid, sums, pressure);
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        BUOY_DISPATCH(AccelerateBlock, params.simd)(sets, params, fluid, sums, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
