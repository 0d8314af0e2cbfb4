#include "sph/dfsph_stages.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/kernel_pairs.hpp"
#include "sph/reduce.hpp"
#include "sph/simd/dfsph_sums_simd.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

// Particles with fewer neighbours than this (fluid and boundary, of about 30 inside the
// fluid) are at the free surface: their density rate is not corrected, or the divergence
// solver would glue the surface together (as in Bender & Koschier's implementation).
constexpr int kSurfaceNeighbours = 20;
// The pressure walls' Jacobi updates are relaxed by this factor. A wall's alpha_b counts only
// the fluid's response to its own kappa_b; the fluid layer next to it answers the same error
// with its own kappa at the same time, so the full update overshoots. Of 0.3, 0.5 (IISPH's
// relaxation, Ihmsen et al. 2014) and 0.7, the still tank settles best at 0.3, the others
// leaving the column moving and its bottom pressure further off (docs/validation.md, "DFSPH:
// the still tank", has the figures).
constexpr float kWallRelaxation = 0.3f;

// With "boundary": "mirror" a wall particle pushes with the fluid particle's kappa_i alone,
// psi_b kappa_i grad W_ib, as in Akinci et al. 2012 and Bender & Koschier's implementation,
// and alpha_i is derived with it. In a still tank that is stable, but the first fluid layer's
// pressure comes out far above rho0 g H, since it alone must hold the column. Pushing with
// twice kappa_i, or kappa_i + kappa_b extrapolated from the fluid, makes the solver's
// operator unsymmetric and kept the column jittering; the pressure walls
// (sph/dfsph_stages.hpp) keep it symmetric and the pressure right (docs/validation.md, "DFSPH:
// the still tank", has the figures).

// Fills the pairs of the particles [begin, end), one block, with their density (the WCSPH
// summation, sph/wcsph_stages.cpp), neighbour count and factor alpha_i (Bender & Koschier
// 2017, eq. 11, the boundary's share in the gradient sum): one pass over the grid.
template <class Kernels>
void gather_block(const NeighbourSets& sets, const KernelConstants& k, bool wall_pairs,
                  FluidState& fluid, PairGradients& pairs, float* alpha, size_t begin, size_t end) {
    PairGradients::Block& block = pairs.blocks[begin / kSimdBlock];
    block.used = 0;
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;  // closer: no direction (as compute_accelerations)
    const float *x = fluid.x.data(), *y = fluid.y.data(), *z = fluid.z.data();
    for (size_t i = begin; i < end; ++i) {
        const float xi = x[i], yi = y[i], zi = z[i];
        pairs.first[i] = uint32_t(block.used);
        float gx = 0.0f, gy = 0.0f, gz = 0.0f, squares = 0.0f;
        float fluid_sum = 0.0f;
        int count = 0;
        for_each_neighbour(sets.grid, sets.fluid_cells, x, y, z, xi, yi, zi, k.h2,
                           [&](uint32_t j, float dx, float dy, float dz, float r2) {
                               fluid_sum += Kernels::density(k, r2);
                               ++count;
                               if (r2 < r2_min) return;
                               const float g = m * Kernels::grad_over_r(k, std::sqrt(r2));
                               const float ax = g * dx, ay = g * dy, az = g * dz;
                               block.push(int32_t(j), ax, ay, az);
                               gx += ax, gy += ay, gz += az;
                               squares += ax * ax + ay * ay + az * az;
                           });
        pairs.split[i] = uint32_t(block.used);
        // The walls and bodies: density, gradient sum and its flux of the bodies' velocities;
        // with pressure walls, the walls' pairs too.
        float boundary_sum = 0.0f, wx = 0.0f, wy = 0.0f, wz = 0.0f, flux = 0.0f;
        auto add_boundary = [&](const BoundaryParticles& set, const CellRanges& cells,
                                const float* ux, const float* uy, const float* uz, bool store) {
            for_each_neighbour(sets.grid, cells, set.x.data(), set.y.data(), set.z.data(), xi, yi,
                               zi, k.h2, [&](uint32_t b, float dx, float dy, float dz, float r2) {
                                   boundary_sum += set.psi[b] * Kernels::density(k, r2);
                                   ++count;
                                   if (r2 < r2_min) return;
                                   const float g =
                                       set.psi[b] * Kernels::grad_over_r(k, std::sqrt(r2));
                                   const float ax = g * dx, ay = g * dy, az = g * dz;
                                   wx += ax, wy += ay, wz += az;
                                   if (ux) flux += ux[b] * ax + uy[b] * ay + uz[b] * az;
                                   if (store) block.push(int32_t(b), ax, ay, az);
                               });
        };
        add_boundary(sets.boundary, sets.boundary_cells, nullptr, nullptr, nullptr, wall_pairs);
        pairs.last[i] = uint32_t(block.used);
        if (sets.has_bodies()) {
            const BodyBoundary& body = *sets.bodies;
            add_boundary(body.particles, *sets.body_cells, body.vx.data(), body.vy.data(),
                         body.vz.data(), false);
        }
        fluid.density[i] = m * fluid_sum + boundary_sum;
        fluid.neighbours[i] = uint16_t(std::min(count - 1, 65535));  // self is not a neighbour
        pairs.wall_x[i] = wx, pairs.wall_y[i] = wy, pairs.wall_z[i] = wz;
        pairs.wall_flux[i] = flux;
        gx += wx, gy += wy, gz += wz;
        const float denominator = gx * gx + gy * gy + gz * gz + squares;
        alpha[i] = denominator > 0.0f ? 1.0f / denominator : 0.0f;  // alone: no pressure
    }
}

// The pressure walls' rows, for the active walls [begin, end) (positions in walls.active),
// one block: each one's fluid neighbours j and m grad W_bj, its density (its walls' share
// and the fluid's) and its factor alpha_b = 1 / sum_j |m grad W_bj|^2 (a wall does not move:
// only the fluid's response to its kappa_b counts).
template <class Kernels>
void gather_wall_block(const NeighbourSets& sets, const KernelConstants& k, const float* share,
                       const FluidState& fluid, DfsphState::Walls& walls, size_t begin,
                       size_t end) {
    PairGradients& pairs = walls.pairs;
    PairGradients::Block& block = pairs.blocks[begin / kSimdBlock];
    block.used = 0;
    const float m = fluid.mass;
    const float r2_min = 1e-12f * k.h2;
    const BoundaryParticles& w = sets.boundary;
    for (size_t a = begin; a < end; ++a) {
        const size_t b = walls.active[a];
        pairs.first[a] = uint32_t(block.used);
        float fluid_sum = 0.0f, squares = 0.0f;
        for_each_neighbour(sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(),
                           fluid.z.data(), w.x[b], w.y[b], w.z[b], k.h2,
                           [&](uint32_t j, float dx, float dy, float dz, float r2) {
                               fluid_sum += Kernels::density(k, r2);
                               if (r2 < r2_min) return;
                               const float g = m * Kernels::grad_over_r(k, std::sqrt(r2));
                               const float ax = g * dx, ay = g * dy, az = g * dz;
                               block.push(int32_t(j), ax, ay, az);
                               squares += ax * ax + ay * ay + az * az;
                           });
        pairs.split[a] = pairs.last[a] = uint32_t(block.used);
        walls.density[b] = share[b] + m * fluid_sum;
        walls.alpha[b] = squares > 0.0f ? std::min(1.0f / squares, walls.alpha_cap) : 0.0f;
    }
}

// D rho_b / Dt = sum_j m (0 - v_j) . grad W_bj for the active wall at position a.
inline float wall_density_rate(const PairGradients& pairs, const FluidState& fluid, size_t a) {
    const PairGradients::Block& blk = PairGradients::block_of(pairs.blocks, a);
    float rate = 0.0f;
    for (uint32_t p = pairs.first[a]; p < pairs.last[a]; ++p) {
        const size_t j = size_t(blk.neighbour(p));
        const float* g = blk.gradient(p);
        rate -= fluid.vx[j] * g[0] + fluid.vy[j] * g[1] + fluid.vz[j] * g[2];
    }
    return rate;
}

// D rho_i / Dt = sum_j m (v_i - v_j) . grad W_ij + sum_b psi_b (v_i - v_b) . grad W_ib.
inline float density_rate(const PairGradients& pairs, const FluidState& fluid, size_t i) {
    const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
    const float vxi = fluid.vx[i], vyi = fluid.vy[i], vzi = fluid.vz[i];
    float rate = 0.0f;
    for (uint32_t p = pairs.first[i]; p < pairs.split[i]; ++p) {
        const size_t j = size_t(b.neighbour(p));
        const float* g = b.gradient(p);
        rate +=
            (vxi - fluid.vx[j]) * g[0] + (vyi - fluid.vy[j]) * g[1] + (vzi - fluid.vz[j]) * g[2];
    }
    return rate + (vxi * pairs.wall_x[i] + vyi * pairs.wall_y[i] + vzi * pairs.wall_z[i]) -
           pairs.wall_flux[i];
}

// v_i -= dt [sum_j m (kappa_i + kappa_j) grad W_ij + sum_b psi_b (kappa_i + kappa_b) grad W_ib]
// for all i: the symmetric pressure impulse of p = kappa rho^2 (momentum-conserving between
// fluid particles), the boundary mirroring kappa_i, plus the pressure walls' own kappa_b.
void apply_impulses(const PairGradients& pairs, float dt, const float* kappa,
                    const float* kappa_wall, FluidState& fluid) {
    const long n = long(fluid.size());
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n; ++il) {
        const size_t i = size_t(il);
        const PairGradients::Block& b = PairGradients::block_of(pairs.blocks, i);
        const float ki = kappa[i];
        float sx = 0.0f, sy = 0.0f, sz = 0.0f;
        for (uint32_t p = pairs.first[i]; p < pairs.split[i]; ++p) {
            const float f = ki + kappa[b.neighbour(p)];
            const float* g = b.gradient(p);
            sx += f * g[0], sy += f * g[1], sz += f * g[2];
        }
        sx += ki * pairs.wall_x[i], sy += ki * pairs.wall_y[i], sz += ki * pairs.wall_z[i];
        for (uint32_t p = pairs.split[i]; p < pairs.last[i]; ++p) {
            const float f = kappa_wall[b.neighbour(p)];
            const float* g = b.gradient(p);
            sx += f * g[0], sy += f * g[1], sz += f * g[2];
        }
        // Only velocities are written and only kappa is read: the loop is order-free.
        fluid.vx[i] -= dt * sx, fluid.vy[i] -= dt * sy, fluid.vz[i] -= dt * sz;
    }
}

// out[4 i ... 4 i + 3] = (a[i], b[i], c[i], w ? w[i] : 0) for i in [begin, end): the 4-lane
// record of each particle that the SIMD pair passes load for a neighbour in one go.
void pack_record_range(const float* a, const float* b, const float* c, const float* w, float* out,
                       size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
        out[4 * i] = a[i], out[4 * i + 1] = b[i], out[4 * i + 2] = c[i],
                out[4 * i + 3] = w ? w[i] : 0.0f;
}

// pack_record_range over all n particles, on all threads.
void pack_records(size_t n, const float* a, const float* b, const float* c, const float* w,
                  ParticleFloats& out) {
    out.resize(4 * n);  // no allocation: DfsphState::resize sized it
    float* r = out.data();
    for_each_particle_block(
        n, [&](size_t begin, size_t end) { pack_record_range(a, b, c, w, r, begin, end); });
}

// The passes, on the scalar reference or the SIMD path (sph/simd/dfsph_sums_simd.cpp). With
// velocity4, the SIMD path's blocks also pack their new velocities there (as pack_velocities)
// for the rate pass that follows, in the same pass: one loop over the particles fewer per
// iteration. Returns whether velocity4 now holds the velocities.
bool impulses(const SimdChoice& simd, const PairGradients& pairs, float dt, const float* kappa,
              const float* kappa_wall, FluidState& fluid, ParticleFloats* velocity4 = nullptr) {
    if (simd.scalar) {
        apply_impulses(pairs, dt, kappa, kappa_wall, fluid);
        return false;
    }
    float* packed = nullptr;
    if (velocity4) {
        velocity4->resize(4 * fluid.size());  // no allocation: DfsphState::resize sized it
        packed = velocity4->data();
    }
    const float *vx = fluid.vx.data(), *vy = fluid.vy.data(), *vz = fluid.vz.data();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        simd_pressure_impulses_block(simd, pairs, dt, kappa, kappa_wall, fluid, begin, end);
        if (packed) pack_record_range(vx, vy, vz, nullptr, packed, begin, end);
    });
    return packed != nullptr;
}

// The rate passes' velocities (x, y, z, 0), packed after the last impulses.
void pack_velocities(const FluidState& fluid, ParticleFloats& velocity4) {
    pack_records(fluid.size(), fluid.vx.data(), fluid.vy.data(), fluid.vz.data(), nullptr,
                 velocity4);
}

// The non-pressure accelerations' positions and densities (x, y, z, rho).
void pack_positions(const FluidState& fluid, ParticleFloats& position4) {
    pack_records(fluid.size(), fluid.x.data(), fluid.y.data(), fluid.z.data(), fluid.density.data(),
                 position4);
}

// rate[i] for the fluid and, with pressure walls, rate_wall[b] for the active walls b; then,
// in the same pass, finish(begin, end) over each block of the fluid's particles and
// finish_wall(begin, end) over each block of the active walls (positions in w.active), which
// turn the rates into the solve's errors. `packed`: state.velocity4 holds the velocities
// already (the impulse pass just packed them). One parallel region: the fluid's and the
// walls' passes write different arrays.
template <class Finish, class FinishWall>
void density_rates(const SimdChoice& choice, const FluidState& fluid, DfsphState& state,
                   float* rate, float* rate_wall, bool packed, Finish&& finish,
                   FinishWall&& finish_wall) {
    const DfsphState::Walls& w = state.walls;
    const bool simd = !choice.scalar;
    if (simd && !packed) pack_velocities(fluid, state.velocity4);
    const float* velocity4 = state.velocity4.data();
    const size_t n = fluid.size(), nw = rate_wall ? w.active.size() : 0;
    const long blocks = long((n + kSimdBlock - 1) / kSimdBlock);
    const long wall_blocks = long((nw + kSimdBlock - 1) / kSimdBlock);
#pragma omp parallel
    {
#pragma omp for schedule(static) nowait
        for (long b = 0; b < blocks; ++b) {
            const size_t begin = size_t(b) * kSimdBlock, end = std::min(n, begin + kSimdBlock);
            if (simd)
                simd_density_rate_block(choice, state.pairs, velocity4, rate, begin, end);
            else
                for (size_t i = begin; i < end; ++i) rate[i] = density_rate(state.pairs, fluid, i);
            finish(begin, end);
        }
#pragma omp for schedule(static)
        for (long b = 0; b < wall_blocks; ++b) {
            const size_t begin = size_t(b) * kSimdBlock, end = std::min(nw, begin + kSimdBlock);
            if (simd)
                simd_wall_density_rate_block(choice, w.pairs, w.active.data(), velocity4, rate_wall,
                                             begin, end);
            else
                for (size_t a = begin; a < end; ++a)
                    rate_wall[w.active[a]] = wall_density_rate(w.pairs, fluid, a);
            finish_wall(begin, end);
        }
    }
}

// The active walls: those in some fluid particle's wall pairs (the relation within h is
// symmetric), in ascending order. The marks are set on all threads (a mark is only ever set
// to 1, so the order of the stores does not matter); the list is then read off in order.
void find_active_walls(const PairGradients& pairs, DfsphState::Walls& walls) {
    uint8_t* reached = walls.reached.data();
    const long walls_count = long(walls.reached.size()), n = long(pairs.size());
#pragma omp parallel
    {
#pragma omp for schedule(static)
        for (long b = 0; b < walls_count; ++b) reached[b] = 0;
#pragma omp for schedule(static)
        for (long il = 0; il < n; ++il) {
            const size_t i = size_t(il);
            const PairGradients::Block& block = PairGradients::block_of(pairs.blocks, i);
            for (uint32_t p = pairs.split[i]; p < pairs.last[i]; ++p)
                __atomic_store_n(&reached[block.neighbour(p)], uint8_t(1), __ATOMIC_RELAXED);
        }
    }
    walls.active.clear();
    for (long b = 0; b < walls_count; ++b)
        if (reached[b]) walls.active.push_back(uint32_t(b));
}

// The solvers' shared iteration: source[i] is the error to remove (an excess density, or a
// rate times dt), kappa = source alpha / dt^2 its correction, accumulated into total (and the
// fluid's into applied, the step's pressure); the pressure walls' likewise (walls.source,
// total_wall; nothing reads a wall's pressure after the step). The error is the fluid's mean.
template <class Measure>
SolveStats iterate(const FluidParams& params, float dt, float tolerance, int min_iterations,
                   int max_iterations, ParticleFloats& total, ParticleFloats& total_wall,
                   FluidState& fluid, DfsphState& state, Measure&& measure) {
    const long n = long(fluid.size());
    DfsphState::Walls& w = state.walls;
    const long nw = long(w.active.size());
    const double rho0 = params.rest_density;
    SolveStats stats;
    const DfsphSplit* split = state.split;
    // Split: the owned particles of every part (an empty part still takes part in each
    // exchange and sum, as every other part does).
    const double count =
        split ? split->sum_over_parts(
                    double(n - std::count(split->ghost->begin(), split->ghost->begin() + n, 1)))
              : double(n);
    if (count == 0.0) return stats;
    // measure(packed): the sources from the present velocities; `packed` as density_rates.
    // Split, the ghosts' velocities come from their owners first (the rate pass then packs them
    // itself).
    auto error = [&](bool packed) {
        if (!split) {
            measure(packed);
            return deterministic_sum(size_t(n), [&](size_t i) { return double(state.source[i]); }) /
                   (count * rho0);
        }
        split->update_ghost_velocities(fluid);
        measure(false);
        const uint8_t* ghost = split->ghost->data();
        return split->sum_over_parts(deterministic_sum(size_t(n), [&](size_t i) {
            return ghost[i] ? 0.0 : double(state.source[i]);
        })) / (count * rho0);
    };
    stats.mean_error = error(false);
    const float inv_dt2 = 1.0f / (dt * dt);
    while (stats.iterations < max_iterations &&
           (stats.iterations < min_iterations || stats.mean_error > tolerance)) {
        // The fluid's and the walls' kappa: different arrays, one parallel region.
#pragma omp parallel
        {
#pragma omp for schedule(static) nowait
            for (long i = 0; i < n; ++i) {
                state.source[i] *= state.alpha[i] * inv_dt2;  // now this iteration's kappa
                total[i] += state.source[i];
                state.applied[i] += state.source[i];
            }
#pragma omp for schedule(static)
            for (long a = 0; a < nw; ++a) {
                const size_t b = w.active[size_t(a)];
                w.source[b] *= kWallRelaxation * w.alpha[b] * inv_dt2;
                total_wall[b] += w.source[b];
            }
        }
        // The SIMD path's impulses pack the velocities that the next measure's rates read.
        const bool packed = impulses(params.simd, state.pairs, dt, state.source.data(),
                                     w.source.data(), fluid, &state.velocity4);
        stats.mean_error = error(packed);
        ++stats.iterations;
    }
    return stats;
}

// The pairs are the step's: gathered by compute_density_and_factor for these very particles.
void check_pairs_match(const FluidState& fluid, const DfsphState& state) {
    if (state.pairs.size() != fluid.size())
        throw std::logic_error(
            "DFSPH solve without compute_density_and_factor on the current particles");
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

DensityStats compute_density_and_factor(const NeighbourSets& sets, const FluidParams& params,
                                        FluidState& fluid, DfsphState& state,
                                        const ParticleFloats* wall_share) {
    state.resize(fluid.size());
    state.pairs.resize(fluid.size());
    const bool walls = state.pressure_walls && wall_share != nullptr;
    if (!params.simd.scalar)
        simd_gather_pairs(sets, params, walls, fluid, state.pairs, state.alpha.data());
    else
        with_kernel_pair(params.kernel_pair, [&](auto kernels) {
            for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
                gather_block<decltype(kernels)>(sets, params.kernel, walls, fluid, state.pairs,
                                                state.alpha.data(), begin, end);
            });
        });
    DfsphState::Walls& w = state.walls;
    w.active.clear();  // no wall takes part unless gathered below
    if (walls) {
        w.resize(sets.boundary.size());
        find_active_walls(state.pairs, w);
        w.pairs.resize(w.active.size());
        if (!params.simd.scalar)
            simd_gather_wall_pairs(sets, params, wall_share->data(), fluid, w);
        else
            with_kernel_pair(params.kernel_pair, [&](auto kernels) {
                for_each_particle_block(w.active.size(), [&](size_t begin, size_t end) {
                    gather_wall_block<decltype(kernels)>(sets, params.kernel, wall_share->data(),
                                                         fluid, w, begin, end);
                });
            });
    }
    if (state.alpha_cap > 0.0f) {
        const long n = long(fluid.size());
        const float cap = state.alpha_cap;
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) state.alpha[size_t(i)] = std::min(state.alpha[size_t(i)], cap);
    }
    return density_stats(params, fluid);
}

bool compute_non_pressure_accelerations(const NeighbourSets& sets, const FluidParams& params,
                                        FluidState& fluid, DfsphState& state) {
    // Surface tension needs the colour field's sums, which the grid pass adds up with the
    // rest; the walls' and bodies' no-slip terms come from their own passes either way.
    const bool pairs_serve =
        !params.simd.scalar && !params.muller_tension() && state.pairs.size() == fluid.size();
    if (!pairs_serve) {
        compute_accelerations(sets, params, fluid, /*pressure=*/false);
        return false;
    }
    std::fill(fluid.pressure.begin(), fluid.pressure.end(), 0.0f);
    pack_positions(fluid, state.position4);
    pack_velocities(fluid, state.velocity4);
    simd_viscous_accelerations(state.pairs, state.position4.data(), state.velocity4.data(), params,
                               fluid);
    simd_add_boundary_forces_and_gravity(sets, params, fluid, /*pressure=*/false);
    return true;
}

SolveStats solve_divergence(const FluidParams& params, float dt, const DfsphDef& settings,
                            FluidState& fluid, DfsphState& state) {
    check_pairs_match(fluid, state);
    const long n = long(fluid.size());
    DfsphState::Walls& w = state.walls;
    const long nw = long(w.active.size());
    ParticleFloats& total = state.kappa_divergence;
    ParticleFloats& total_wall = w.kappa_divergence;
    // The divergence solve opens the step: what it applies starts the step's pressure.
    if (settings.warm_start) {
        // Half of last step's kappa, as in Bender & Koschier's implementation: the full one
        // overshoots where the flow has changed.
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) state.applied[i] = 0.5f * total[i];
#pragma omp parallel for schedule(static)
        for (long a = 0; a < nw; ++a) {
            const size_t b = w.active[size_t(a)];
            w.source[b] = 0.5f * total_wall[b];
        }
        impulses(params.simd, state.pairs, dt, state.applied.data(), w.source.data(), fluid);
    } else {
        std::fill(state.applied.begin(), state.applied.end(), 0.0f);
    }
    std::fill(total.begin(), total.end(), 0.0f);
    std::fill(total_wall.begin(), total_wall.end(), 0.0f);
    // Error: dt max(0, D rho / Dt), compression only, not at the free surface.
    float* source = state.source.data();
    auto measure = [&](bool packed) {
        density_rates(
            params.simd, fluid, state, source, nullptr, packed,
            [&](size_t begin, size_t end) {
                for (size_t i = begin; i < end; ++i) {
                    const bool inside = fluid.neighbours[i] >= kSurfaceNeighbours;
                    source[i] = inside ? dt * std::max(0.0f, source[i]) : 0.0f;
                }
            },
            [](size_t, size_t) {});
    };
    // The walls take no part in the divergence solve (their sources stay 0): in the still
    // tank it did not settle the column better (0.042 against 0.038 m/s at a relaxation of
    // 0.5) and would cost a pass per iteration.
    std::fill(w.source.begin(), w.source.end(), 0.0f);
    return iterate(params, dt, settings.divergence_tolerance, 1, settings.max_iterations, total,
                   total_wall, fluid, state, measure);
}

SolveStats solve_density(const FluidParams& params, float dt, const DfsphDef& settings,
                         FluidState& fluid, DfsphState& state) {
    check_pairs_match(fluid, state);
    const long n = long(fluid.size());
    DfsphState::Walls& w = state.walls;
    const long nw = long(w.active.size());
    const float rho0 = params.rest_density;
    ParticleFloats& total = state.kappa_density;
    ParticleFloats& total_wall = w.kappa_density;
    if (settings.warm_start) {
        impulses(params.simd, state.pairs, dt, total.data(), total_wall.data(), fluid);
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) state.applied[i] += total[i];
    }
    std::fill(total.begin(), total.end(), 0.0f);
    std::fill(total_wall.begin(), total_wall.end(), 0.0f);
    // Error: the density predicted after dt above rest, rho_i + dt D rho_i / Dt - rho0.
    float* source = state.source.data();
    auto measure = [&](bool packed) {
        density_rates(
            params.simd, fluid, state, source, nw > 0 ? w.source.data() : nullptr, packed,
            [&](size_t begin, size_t end) {
                for (size_t i = begin; i < end; ++i) {
                    const float predicted = fluid.density[i] + dt * source[i];
                    source[i] = std::max(0.0f, predicted - rho0);
                }
            },
            [&](size_t begin, size_t end) {
                for (size_t a = begin; a < end; ++a) {
                    const size_t b = w.active[a];
                    const float predicted = w.density[b] + dt * w.source[b];
                    w.source[b] = std::max(0.0f, predicted - rho0);
                }
            });
    };
    const SolveStats stats =
        iterate(params, dt, settings.density_tolerance, settings.min_iterations,
                settings.max_iterations, total, total_wall, fluid, state, measure);
    // The next step's warm start of a wall: what its owner found, the one part where all of the
    // wall's fluid neighbours are.
    if (state.split) state.split->walls_from_owners(total_wall);
    return stats;
}

}  // namespace buoy
