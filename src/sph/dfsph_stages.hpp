#pragma once
// The stages of a divergence-free SPH step (Bender & Koschier 2015, 2017): the factor alpha_i,
// the divergence-free solver and the constant-density solver. Both solvers correct the
// velocities directly with pressure impulses and iterate (Jacobi) until the mean error is
// below a tolerance. Fluid arrays must be sorted by the grid's cells; walls and bodies enter
// as Akinci et al. 2012 boundary particles (psi_b) that mirror the fluid particle's kappa.
//
// Written in the mass form of this project's WCSPH: kappa_i is p_i / rho_i^2, so the velocity
// update of an iteration is the symmetric pressure acceleration times dt,
//   v_i -= dt [sum_j m (kappa_i + kappa_j) grad W_ij + sum_b psi_b kappa_i grad W_ib],
// and kappa_i rho_i^2 is a pressure in pascal (the one the output and the bodies see).
#include <cstdint>
#include <functional>
#include <vector>

#include "base/padded_vector.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/pair_gradients.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// A world split over processes (sim/fluid_exchange.hpp): the fluid's arrays hold ghosts
// beside the owned particles, two support radii deep. A ghost within one support radius of an
// owned particle then has all its own neighbours, so its rate and kappa come out as its
// owner's as long as the ghosts' velocities are its owners': the solvers have them set so
// before each rate pass, sum their error over the owned particles of every part, and take each
// wall's warm start from the part owning it; the iterations are then the single process's.
struct DfsphSplit {
    const std::vector<uint8_t>* ghost = nullptr;  // 1 for a ghost
    std::function<void(FluidState&)> update_ghost_velocities;
    std::function<double(double)> sum_over_parts;
    // Each value, a wall particle's, set to the one of the part that owns the wall's cell.
    std::function<void(ParticleFloats&)> walls_from_owners;
};

// Per-particle arrays of the solvers, kept in the fluid's (cell-sorted) order.
struct DfsphState {
    ParticleFloats alpha;  // 1 / (|sum m grad W|^2 + sum |m grad W|^2) [m^8/kg^2]
    // p / rho^2 that each solver's iterations added this step [m^5/(kg s^2)]: the next step's
    // warm start (as in Bender & Koschier's implementation, the warm start itself is not
    // carried on, so a kappa that overshot is not applied again and again).
    ParticleFloats kappa_density;
    ParticleFloats kappa_divergence;
    ParticleFloats applied;  // p / rho^2 of all the impulses of the step, warm start included
    ParticleFloats source;   // scratch: excess density or density rate, then kappa
    // Scratch of the SIMD density rates: the fluid's velocities as (x, y, z, 0), one 4-lane
    // load per neighbour (sph/pair_gradients.hpp), packed before each rate pass.
    ParticleFloats velocity4;
    // Scratch of the SIMD non-pressure accelerations: (x, y, z, rho) per particle, likewise.
    ParticleFloats position4;
    // Largest alpha allowed (0: none): kAlphaCapFactor times the alpha of a particle inside
    // a full lattice (lattice_alpha). A particle whose gradients nearly cancel, as one pushed
    // in among wall particles does, would otherwise get an alpha a thousand times the usual
    // and a kappa that throws it out of the tank in one step.
    float alpha_cap = 0.0f;
    // The step's pairs and their m grad W_ij, gathered with alpha (sph/pair_gradients.hpp).
    PairGradients pairs;
    // Set while the world runs split over processes.
    const DfsphSplit* split = nullptr;

    // Pressure boundaries (when `pressure_walls`): the wall particles (walls and obstacles,
    // sampled like fluid on its lattice with the fluid's mass) are unknowns of the solvers
    // like fluid particles whose velocity is held at zero. A wall particle's density sums its
    // fluid neighbours and its walls' share; the solvers keep it at rest density with a
    // kappa_b >= 0 of its own, which pushes the fluid next to it by
    // psi_b (kappa_i + kappa_b) grad W_ib, WCSPH's symmetric term. The operator stays the
    // transpose of the density rate's, so the Jacobi iteration converges as it does without.
    bool pressure_walls = false;
    struct Walls {
        // The step's active walls: those some fluid particle reaches (ascending). The loops
        // run over them; the per-wall arrays below are indexed by wall, `pairs` by position
        // in `active` (its fluid neighbours j, m grad W_bj).
        std::vector<uint32_t> active;
        std::vector<uint8_t> reached;  // scratch of the active list
        PairGradients pairs;
        ParticleFloats alpha, density, kappa_density, kappa_divergence, source;
        float alpha_cap = 0.0f;  // as DfsphState::alpha_cap
        void resize(size_t n) {
            alpha.resize(n), density.resize(n), kappa_density.resize(n, 0.0f);
            kappa_divergence.resize(n, 0.0f), source.resize(n, 0.0f);
            reached.resize(n);
        }
        // Bytes held per wall particle, its pairs left out (PairGradients::bytes).
        static constexpr size_t bytes_per_particle = 5 * sizeof(float) + 1 + sizeof(uint32_t);
    } walls;

    void resize(size_t n) {
        alpha.resize(n), kappa_density.resize(n, 0.0f), kappa_divergence.resize(n, 0.0f);
        applied.resize(n, 0.0f), source.resize(n), velocity4.resize(4 * n);
        position4.resize(4 * n);
    }
    // Bytes per particle of the arrays above, the pairs' left out (PairGradients::bytes).
    static constexpr size_t bytes_per_particle = 13 * sizeof(float);
};

struct SolveStats {
    int iterations = 0;
    double mean_error = 0.0;  // relative, as the tolerance
};

// alpha_i (Bender & Koschier 2017, eq. 11, with the boundary's share of the gradient sum).
// The factor of a particle inside a full cubic lattice of the given spacing, where the
// gradients sum to zero: 1 / sum_j |m grad W_ij|^2.
float lattice_alpha(const FluidParams& params);
// Normal particles stay within about 3.3 times lattice_alpha (seed20k, the tanks of the
// tests); the cap sits above that.
constexpr float kAlphaCapFactor = 5.0f;

// The density and neighbour count of every particle (as compute_density), its alpha_i, and
// the step's pairs in state.pairs that the solvers below use, in one pass over the grid:
// call it after the fluid has moved and before they run.
// With pressure_walls, wall_share is each wall particle's density from the walls alone
// (compute_wall_share).
DensityStats compute_density_and_factor(const NeighbourSets& sets, const FluidParams& params,
                                        FluidState& fluid, DfsphState& state,
                                        const ParticleFloats* wall_share = nullptr);

// The step's non-pressure accelerations (viscosity, artificial viscosity, surface tension,
// gravity), every fluid pressure set to 0: compute_accelerations(sets, params, fluid, false).
// On the SIMD path, where the scene has no surface tension, the fluid pairs' terms are summed
// over the pairs that compute_density_and_factor stored in state.pairs (nothing has moved
// since) instead of walking the grid again, and the walls' and bodies' no-slip terms and
// gravity come from the force sums' boundary passes. Returns whether the pairs served.
bool compute_non_pressure_accelerations(const NeighbourSets& sets, const FluidParams& params,
                                        FluidState& fluid, DfsphState& state);

// Makes the velocity field divergence-free: D rho_i / Dt = 0 where the fluid is compressing
// (Bender & Koschier 2017, sec. 4.1). dt converts the stored kappa to impulses.
SolveStats solve_divergence(const FluidParams& params, float dt, const DfsphDef& settings,
                            FluidState& fluid, DfsphState& state);

// Corrects the velocities so that the density predicted after dt is rho0 wherever it would
// be above (Bender & Koschier 2017, sec. 4.2).
SolveStats solve_density(const FluidParams& params, float dt, const DfsphDef& settings,
                         FluidState& fluid, DfsphState& state);

}  // namespace buoy
