#pragma once
// The stages of one weakly compressible SPH step (Müller et al. 2003; Becker & Teschner
// 2007), each a loop over flat arrays. Fluid arrays must be sorted by the grid's cells.
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"
#include "sph/pair_visit_log.hpp"

#include <array>
#include <vector>

#include "base/padded_vector.hpp"

namespace buoy {

// The continuity density's rate, which the density pass gives along with the sums
// (Simulation's refresh then advances the carried density by the last step with it):
//   d rho_i/dt = sum_j m u_ij . grad W_ij + sum_b psi_b (u_i - u_b) . grad W_ib + D_i,
// the continuity equation with the walls and bodies as particles of mass psi_b moving at u_b
// (Monaghan 1992; Akinci et al. 2012's boundary masses), exactly the time derivative of the
// summed density, and where params.diffusion > 0 the diffusive term
//   D_i = 2 delta h_s c0 sum_j (m / rho_j) (rho_i - rho_j - rho0 g . x_ij / K) W'_ij / r_ij
// of Molteni & Colagrossi 2009 (their psi_ij . grad W_ij is 2 (rho_i - rho_j) W' / r), with
// Fourtakas et al. 2019's hydrostatic correction: they subtract the hydrostatic density
// difference rho0 ((1 + rho0 g z_ij / B)^(1/gamma) - 1), here its first order, rho0 g . x_ij
// / K with K = dp/drho at rest, which differs from it by about 1e-3 of itself over a kernel's
// reach (0 for Molteni's term as published). Over fluid pairs only, as in both papers: the
// walls' summed density has no hydrostatic profile of its own to diffuse towards.
// The rate is taken at the step's end, from the positions and velocities after it, so that
// the density and velocity updates form a symplectic Euler pair: from the step's start
// (forward Euler for both) the acoustic modes grow every step, and a still tank blows up.
// With no carried density (null: summation density, where Morris & Monaghan's switch reads
// the rate as the flow's compression, sph/viscosity_switch.hpp) the rate is the velocity
// terms alone.
struct ContinuityRate {
    const float* density = nullptr;  // the carried rho_i, in the fluid's order, or null
    float* rate = nullptr;           // d rho_i / dt, out
    bool on() const { return rate != nullptr; }
};

struct NeighbourSets {
    const GridGeometry& grid;
    const CellRanges& fluid_cells;
    const BoundaryParticles& boundary;  // static walls and obstacles
    const CellRanges& boundary_cells;
    const BodyBoundary* bodies = nullptr;  // the rigid bodies' particles, when there are any
    const CellRanges* body_cells = nullptr;
    // Fluid viscosity against the bodies' surfaces (no-slip coupling).
    bool body_no_slip = false;
    // Float arrays of at least scratch_size elements that the SIMD sums may overwrite (the
    // world lends its re-sort buffers, idle between two sorts); where they are absent or too
    // small for the fluid, the sums allocate their own.
    std::array<float*, 7> scratch{};
    size_t scratch_size = 0;
    // Where the SIMD density pass records, and the force pass of the same step replays, which
    // fluid pairs' candidate vectors hold pairs (pair_visit_log.hpp); none where null.
    PairVisitLog* visit_log = nullptr;
    // With the continuity density the density passes also give its rate (ContinuityRate);
    // they need the walls and, where there are bodies, the bodies' particles in the pass.
    ContinuityRate continuity{};
    // With Morris & Monaghan's switch, each fluid particle's alpha of the artificial viscosity
    // (the force pass takes alpha_ij = (alpha_i + alpha_j) / 2); null: FluidParams' constant.
    const float* artificial_alpha = nullptr;

    bool has_bodies() const { return bodies != nullptr && bodies->size() > 0; }
};

struct DensityStats {
    double mean_neighbours = 0.0;     // fluid + boundary neighbours within h, self excluded
    double mean_density_error = 0.0;  // mean of max(0, rho - rho0) / rho0
    double max_density_error = 0.0;   // max of the same
};

// rho_i = sum_j m W_poly6(x_ij) + sum_b psi_b W_poly6(x_ib)   (Akinci et al. 2012, eq. 6)
DensityStats compute_density(const NeighbourSets& sets, const FluidParams& params,
                             FluidState& fluid);
// compute_density, and compute_boundary_density(sets, params, fluid, walls, wall_share) for
// the walls (`walls` is sets.boundary), in one go: the SIMD path evaluates each fluid-wall
// pair once for both densities. With bodies (sets.bodies->particles) also
// compute_boundary_density(sets, params, fluid, *bodies), each fluid-body pair likewise once.
DensityStats compute_fluid_and_wall_density(const NeighbourSets& sets, const FluidParams& params,
                                            FluidState& fluid, BoundaryParticles& walls,
                                            const ParticleFloats* wall_share,
                                            BoundaryParticles* bodies = nullptr);
// The statistics of densities and neighbour counts already computed.
DensityStats density_stats(const FluidParams& params, const FluidState& fluid);

// density_stats is made of one tally per block of kStatsBlock particles, folded in block
// order, so that a pass over the particles in such blocks (the SIMD density pass) gives the
// same figures, bit for bit, for any number of threads.
constexpr size_t kStatsBlock = 64;
struct DensityTally {
    uint64_t neighbours = 0;
    double error = 0.0;  // sum of max(0, rho - rho0) / rho0
    float worst = 0.0f;  // largest (rho - rho0) / rho0, at least 0
};
DensityTally tally_density(const FluidParams& params, const FluidState& fluid, size_t begin,
                           size_t end);
DensityStats density_stats_of(const DensityTally* tallies, size_t blocks, size_t particles);

// rho_b = sum_j m W(x_bj) + sum_k psi_k W(x_bk) for every boundary particle with fluid in
// reach, k over the walls and the bodies (the others keep rho0 and zero pressure: they exert
// no force). `target` is sets.boundary or sets.bodies->particles.
// The walls' share, sum_k psi_k W(x_bk) over the walls, is constant for particles that do not
// move: pass it as wall_share (from compute_wall_share, once) and it is not summed again.
// The scalar loop on every path: the SIMD path computes the walls' and the bodies' densities
// inside compute_fluid_and_wall_density, each fluid-boundary pair once for both sides.
void compute_boundary_density(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, BoundaryParticles& target,
                              const ParticleFloats* wall_share = nullptr);

// share[b] = sum_k psi_k W(x_bk) over the walls, for every wall particle b.
void compute_wall_share(const NeighbourSets& sets, const FluidParams& params,
                        ParticleFloats& share);

// Equation of state, negative pressures clamped to zero (no tensile instability at the free
// surface). Tait: p = B ((rho/rho0)^gamma - 1); linear: p = k (rho - rho0).
void compute_pressure(const FluidParams& params, const ParticleFloats& density,
                      ParticleFloats& pressure);

// compute_fluid_and_wall_density, then compute_pressure for the fluid, the walls and the
// bodies (where given). The SIMD path applies the equation of state inside the density passes,
// to each column's walls and bodies and each block of fluid as their densities are finished:
// the pressures are written by the thread that wrote the densities, with no pass of their own.
DensityStats compute_density_and_pressure(const NeighbourSets& sets, const FluidParams& params,
                                          FluidState& fluid, BoundaryParticles& walls,
                                          const ParticleFloats* wall_share,
                                          BoundaryParticles* bodies = nullptr);

struct MotionStats {
    float max_speed = 0.0f;
    float max_acceleration = 0.0f;
    bool finite = true;
};

// The fluid's force on each of the bodies' particles (sets.bodies), for pressure coupling:
// arrays of their count, and whether they were filled.
struct BodyParticleForces {
    float *fx = nullptr, *fy = nullptr, *fz = nullptr;
    bool filled = false;
};

// a_i = pressure + viscosity + surface tension + gravity (see wcsph_stages.cpp for the
// formulas and their sources).
// With `pressure` false (DFSPH's non-pressure forces) the fluid's pressures are set to 0, the
// boundary's pressures are not applied, and the loops over walls and bodies are skipped where
// they would then add nothing (free slip): the result is that of the full call with every
// pressure, the fluid's and the boundary's, 0.
// Returns the motion's extremes, as measure_motion gives them after it (the SIMD path measures
// each block of particles as it finishes their accelerations). With `onto_bodies` the SIMD
// path also fills in the fluid's force on each body particle, from the same pair terms that
// the particle adds to its fluid neighbours (their opposite, times m: Newton's third law pair
// by pair); the scalar path leaves it unfilled (body_particle_forces sums it).
MotionStats compute_accelerations(const NeighbourSets& sets, const FluidParams& params,
                                  FluidState& fluid, bool pressure = true,
                                  BodyParticleForces* onto_bodies = nullptr);

// The largest speed and acceleration of the fluid, and whether every position, velocity and
// acceleration is finite.
MotionStats measure_motion(const FluidState& fluid);

// measure_motion over a block of particles [begin, end), folded into `tally` (largest squares
// and a flag: the result is the same in any order of blocks).
struct MotionTally {
    float v2max = 0.0f, a2max = 0.0f;
    int bad = 0;
};
void tally_motion(const FluidState& fluid, size_t begin, size_t end, MotionTally& tally);
// The extremes of `blocks` blocks' tallies.
MotionStats motion_stats_of(const MotionTally* tallies, size_t blocks);

// Symplectic Euler: v += dt a, then x += dt v. Returns the new velocities' maximum and
// whether every new position and velocity is finite (max_acceleration is left 0).
MotionStats integrate(float dt, FluidState& fluid);

// rho = max(floor, rho + dt rate), for the continuity density (its rate from the density
// pass; the floor is rho0, below).
void advance_density(float dt, const float* rate, float floor, ParticleFloats& density);

// Its two halves, for solvers that correct the velocities in between (DFSPH): v += dt a, and
// x += dt v with the same report as integrate.
void add_accelerations(float dt, FluidState& fluid);
MotionStats advance_positions(float dt, FluidState& fluid);

}  // namespace buoy
