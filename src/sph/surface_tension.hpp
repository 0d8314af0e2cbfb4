#pragma once
// The continuum surface force (Brackbill, Kothe & Zemach 1992) in SPH for a fluid with a free
// surface: the stages that give the solver.surface_tension model "csf" (Müller et al. 2003's
// colour-field force, "muller2003", lives in the force pass of wcsph_stages.cpp).
//
// CSF replaces the surface's jump of pressure by a force per unit volume at the interface,
//   f = sigma kappa grad c,
// with c the colour (1 in the fluid, 0 outside), so that its integral across the interface is
// sigma kappa, Laplace's pressure jump. In SPH (Morris 2000's colour gradient, normal and
// curvature; Adami, Hu & Adams 2010), with each fluid particle's rest volume V_j = m / rho0
// and the walls and bodies filled with colour (V_b = psi_b / rho0), so that only the surface
// towards the air pulls:
//   g_i = sum_j V_j grad W_ij + sum_b V_b grad W_ib          (grad c_i, pointing into the fluid)
//   n_i = -<g>_i / |<g>_i|,  <g>_i = sum_j V_j W_ij g_j / sum_j V_j W_ij   (j over the fluid,
//         i included; the outward normal, defined where |<g>_i| h > kCsfNormalThreshold)
//   kappa_i = 2 sum_j V_j (n_j - n_i) . P_i grad W_ij / sum_j V_j (-W'_ij / r_ij) |P_i x_ij|^2
//   a_i -= 2 sigma <kappa>_i |g_i| n_i / rho0
//   <kappa>_i = sum_j V_j W_ij kappa_j / sum_j V_j W_ij             (j over the fluid, i included)
// with P_i = I - n_i n_i the projection on i's tangent plane, and the sums of kappa and
// <kappa> over the neighbours with a normal (as Morris 2000 does: elsewhere its direction is
// noise). Four corrections to the published forms, each measured on the Laplace drop
// (docs/validation.md, "Surface tension"; docs/notes/2026-12-24-csf-surface-tension.md):
// - The rest volume m / rho0, not m / rho_j: a summed density (DFSPH's, or WCSPH's
//   "summation") falls short at the free surface for want of neighbours, not because the
//   fluid there has expanded, and m / rho_j would weigh the surface's particles, where the
//   force acts, as if they were larger than they are.
// - The normal is taken from the gradient smoothed over the neighbours: from the raw g_i the
//   normals of a particle-scale rough surface make the curvature several times too large.
// - kappa is the surface divergence of n: the derivative of n along the surface (P_i), over the
//   tangential moment of the neighbours (the denominator), in place of Morris's division by
//   the Shepard sum, which is right for a value but not for a derivative over a support the
//   surface cuts off. For a field n with n_j - n_i = G x_ji and G tangential (a surface of
//   curvatures k1, k2: tr G = k1 + k2), the ratio is exactly tr G whatever neighbours there
//   are; over a full support the denominator is 2 and this is the usual divergence.
// - One phase: the force is doubled. The fluid's pressure term at a free surface, with every
//   pressure p, is -sum_j m 2 p / rho^2 grad W_ij = -2 p g_i / rho: the same g_i, twice p. So
//   the force above balances it particle by particle at p = sigma kappa, Laplace's jump (a
//   two-phase model has the air's particles carry the other half).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <vector>

#include "base/padded_vector.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// |<g>| h above which a particle's normal is defined. Across a flat surface |g| h runs from
// about 1 at the outer particles to 0 a support inside; lower thresholds let the disordered
// interior's noise in.
constexpr float kCsfNormalThreshold = 0.25f;
// The curvature's denominator (a full support's is 2) below which a particle has too few
// neighbours with a normal to tell its curvature: a lone drop of a few particles.
constexpr float kCsfMinMoment = 0.1f;

// Per fluid particle, in the fluid's order: g, |g|, and for CSF the outward unit normal (0
// where undefined) and the curvature before its smoothing. Akinci's model uses the first four
// arrays only and leaves the others empty.
struct SurfaceNormals {
    ParticleFloats gx, gy, gz;       // grad c [1/m]
    ParticleFloats colour_gradient;  // |grad c| [1/m]
    ParticleFloats nx, ny, nz;
    ParticleFloats curvature;  // kappa [1/m], before its smoothing
    // CSF: 1 where |g| is within a hair of the normal's threshold or above it, else 0.
    std::vector<uint8_t> steep;
    // CSF: 1 where a fluid neighbour (or the particle) is steep: the surface band, the only
    // particles that can have a normal; and the band's particles in increasing order, which
    // the later passes visit alone.
    std::vector<uint8_t> in_band;
    std::vector<uint32_t> band;

    void resize(size_t n, bool with_normals) {
        for (auto* a : arrays(with_normals)) a->resize(n);
        if (with_normals) steep.resize(n), in_band.resize(n);
    }
    void reserve(size_t n, bool with_normals) {
        for (auto* a : arrays(with_normals)) a->reserve(n);
        if (with_normals) steep.reserve(n), in_band.reserve(n), band.reserve(n);
    }
    static constexpr size_t bytes_per_particle(bool with_normals) {
        return with_normals ? 9 * sizeof(float) + 2 : 4 * sizeof(float);
    }

  private:
    std::vector<ParticleFloats*> arrays(bool with_normals) {
        if (!with_normals) return {&gx, &gy, &gz, &colour_gradient};
        return {&gx, &gy, &gz, &colour_gradient, &nx, &ny, &nz, &curvature};
    }
};

// Akinci et al. 2013, eq. 2 (the cohesion spline) and eq. 7 (the adhesion kernel) over the
// support radius h, their constants taken once.
struct AkinciKernels {
    float h, cohesion_scale, cohesion_offset, adhesion_scale;
    explicit AkinciKernels(float support)
        : h(support),
          cohesion_scale(float(32.0 / (3.14159265358979 * std::pow(double(support), 9.0)))),
          cohesion_offset(float(std::pow(double(support), 6.0) / 64.0)),
          adhesion_scale(float(0.007 / std::pow(double(support), 3.25))) {}
    float cohesion(float r) const {
        if (r > h || r <= 0.0f) return 0.0f;
        const float d = (h - r) * (h - r) * (h - r) * r * r * r;
        return cohesion_scale * (2.0f * r > h ? d : 2.0f * d - cohesion_offset);
    }
    float adhesion(float r) const {
        if (2.0f * r <= h || r > h) return 0.0f;
        // (2 / h) (2r - h)(h - r) >= 0 here, but rounded it may fall below 0 at either end.
        const float base = -4.0f * r * r / h + 6.0f * r - 2.0f * h;
        return adhesion_scale * std::sqrt(std::sqrt(std::max(base, 0.0f)));  // base^(1/4)
    }
};

// steep, in_band and band from the colour gradients (CSF), with every normal and curvature
// zeroed for the passes that follow to fill in the band.
void find_surface_band(const NeighbourSets& sets, const KernelConstants& k, const FluidState& fluid,
                       SurfaceNormals& normals);

// A world split over processes (sim/fluid_exchange.hpp): sets every ghost's values of the
// given arrays (each of the fluid's length) to its owner's.
using GhostUpdate = std::function<void(std::initializer_list<float*>)>;

// g_i and n_i for every fluid particle, from the positions alone (rest volumes). Split over
// processes, the ghosts' g and n are set to their owners' as each is found, so that those
// within a support radius of an owned particle have the curvature their owners find.
void compute_surface_normals(const NeighbourSets& sets, const FluidParams& params,
                             const FluidState& fluid, SurfaceNormals& normals,
                             const GhostUpdate* update_ghosts = nullptr);

// kappa_i from the normals, and a_i -= 2 sigma <kappa>_i |g_i| n_i / rho0.
void add_csf_accelerations(const NeighbourSets& sets, const FluidParams& params,
                           SurfaceNormals& normals, FluidState& fluid);

// Akinci, Akinci & Teschner 2013, "Versatile surface tension and adhesion for SPH fluids":
// pairwise forces, so that momentum is conserved pair by pair (the model "akinci2013", with
// gamma in params.surface_tension, beta in params.adhesion for the walls and per body in
// body_adhesion, indexed like BodyBoundary::body):
//   a_i += sum_j K_ij (-gamma m_j C(r_ij) x_ij / r_ij - gamma (n_i - n_j))      (eqs. 1, 4, 5)
//   K_ij = 2 rho0 / (rho_i + rho_j),  n_i = h g_i (eq. 3, over the fluid only)
//   a_i += sum_b -beta psi_b A(r_ib) x_ib / r_ib                 (eq. 6; walls and bodies)
// with the cohesion spline C (eq. 2) and the adhesion kernel A (eq. 7) over the support h.
// g_i over the fluid only (colour.gx, gy, gz, colour_gradient), for Akinci's normals.
void compute_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                              const FluidState& fluid, SurfaceNormals& colour);
void add_akinci_accelerations(const NeighbourSets& sets, const FluidParams& params,
                              std::span<const float> body_adhesion, const SurfaceNormals& colour,
                              FluidState& fluid);
// The adhesion's reaction on the bodies' particles, the opposite of what each pair gives the
// fluid: f_b += sum_i m beta psi_b A(r_ib) x_ib / r_ib, added to fx, fy, fz (one per body
// particle of sets.bodies).
void add_akinci_adhesion_onto_bodies(const NeighbourSets& sets, const FluidParams& params,
                                     std::span<const float> body_adhesion, const FluidState& fluid,
                                     float* fx, float* fy, float* fz);

}  // namespace buoy
