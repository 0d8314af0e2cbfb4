#pragma once
// SIMD (Highway, dynamic dispatch) versions of the surface-tension passes of
// sph/surface_tension.cpp; each writes what its scalar twin writes (to float rounding).
#include <span>

#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/surface_tension.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// g_i, |g_i| over the fluid with V_j = m / rho_j (Akinci's), or with `csf` over the walls and
// bodies too and with the fluid's rest volumes V_j = m / rho0 (CSF's).
void simd_colour_gradients(const NeighbourSets& sets, const FluidParams& params,
                           const FluidState& fluid, bool csf, SurfaceNormals& out);
// n_i for the particles of out.band (the others' normals are left as they are).
void simd_band_normals(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, SurfaceNormals& out);
// kappa_i, then a_i -= 2 sigma <kappa>_i |g_i| n_i / rho0, for the particles of
// normals.band with a normal.
void simd_add_csf(const NeighbourSets& sets, const FluidParams& params, SurfaceNormals& normals,
                  FluidState& fluid);
// Akinci et al. 2013's cohesion, curvature and adhesion (add_akinci_accelerations).
void simd_add_akinci(const NeighbourSets& sets, const FluidParams& params,
                     std::span<const float> body_adhesion, const SurfaceNormals& colour,
                     FluidState& fluid);

}  // namespace buoy
