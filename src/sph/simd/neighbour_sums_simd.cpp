// SIMD neighbour sums of WCSPH, compiled once per Highway target (foreach_target.h
// re-includes this file) and dispatched at run time to the best one the CPU has. The
// formulas, and the papers they come from, are those of the scalar reference in
// sph/wcsph_stages.cpp; here each instruction handles Lanes(d) candidate neighbours of one
// particle at once. The candidates of a particle are the 9 contiguous index runs of the
// cell-sorted arrays around it (grid.hpp), so every load is a plain contiguous load, no
// gather (sph/simd/simd_kernels-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/neighbour_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Adds sum_j W(x_pj) (weight null) or sum_j w_j W(x_pj) over the set's particles within h
// of p to sum, and how many there were to count.
template <class Kernels>
HWY_INLINE void add_density_over_set(const GridGeometry& g, const CellRanges& cells, const float* x,
                                     const float* y, const float* z, const float* weight,
                                     size_t set_size, const KernelConstants& kc, float px, float py,
                                     float pz, float& sum, size_t& count) {
    with_lanes_for(set_size, [&](auto d) {
        using V = hn::Vec<decltype(d)>;
        const KernelVectors<decltype(d)> k(d, kc);
        V acc = hn::Zero(d);
        size_t found = 0;
        for_each_near_vector(d, k, g, cells, x, y, z, px, py, pz,
                             [&](size_t j, auto near, V, V, V, V r2) {
                                 V w = Kernels::density(k, r2);
                                 if (weight) w = hn::Mul(w, hn::LoadU(d, weight + j));
                                 acc = hn::Add(acc, hn::IfThenElseZero(near, w));
                                 found += hn::CountTrue(d, near);
                             });
        sum += hn::GetLane(hn::SumOfLanes(d, acc));
        count += found;
    });
}

template <class Kernels>
void density_block(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                   size_t begin, size_t end) {
    const KernelConstants& k = params.kernel;
    const float* x = fluid.x.data();
    const float* y = fluid.y.data();
    const float* z = fluid.z.data();
    const BoundaryParticles& walls = sets.boundary;
    const BoundaryParticles* body = sets.has_bodies() ? &sets.bodies->particles : nullptr;
    for (size_t i = begin; i < end; ++i) {
        float fluid_sum = 0.0f, boundary_sum = 0.0f;
        size_t count = 0;
        add_density_over_set<Kernels>(sets.grid, sets.fluid_cells, x, y, z, nullptr, fluid.size(),
                                      k, x[i], y[i], z[i], fluid_sum, count);
        add_density_over_set<Kernels>(sets.grid, sets.boundary_cells, walls.x.data(),
                                      walls.y.data(), walls.z.data(), walls.psi.data(),
                                      walls.size(), k, x[i], y[i], z[i], boundary_sum, count);
        if (body)
            add_density_over_set<Kernels>(sets.grid, *sets.body_cells, body->x.data(),
                                          body->y.data(), body->z.data(), body->psi.data(),
                                          body->size(), k, x[i], y[i], z[i], boundary_sum, count);
        fluid.density[i] = fluid.mass * fluid_sum + boundary_sum;
        fluid.neighbours[i] = uint16_t(std::min<size_t>(count - 1, 65535));  // self excluded
    }
}

void DensityBlock(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                  size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        density_block<decltype(kernels)>(sets, params, fluid, begin, end);
    });
}

template <class Kernels>
void boundary_density_block(const NeighbourSets& sets, const FluidParams& params,
                            const FluidState& fluid, BoundaryParticles& target,
                            const float* wall_share, size_t begin, size_t end) {
    const KernelConstants& k = params.kernel;
    const BoundaryParticles& walls = sets.boundary;
    const BoundaryParticles* body = sets.has_bodies() ? &sets.bodies->particles : nullptr;
    for (size_t b = begin; b < end; ++b) {
        const float px = target.x[b], py = target.y[b], pz = target.z[b];
        float fluid_sum = 0.0f, boundary_sum = 0.0f;
        size_t reached = 0;
        add_density_over_set<Kernels>(sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(),
                                      fluid.z.data(), nullptr, fluid.size(), k, px, py, pz,
                                      fluid_sum, reached);
        if (reached == 0) {
            target.density[b] = params.rest_density;  // zero pressure; no fluid feels it
            continue;
        }
        size_t unused = 0;
        if (wall_share)
            boundary_sum = wall_share[b];
        else
            add_density_over_set<Kernels>(sets.grid, sets.boundary_cells, walls.x.data(),
                                          walls.y.data(), walls.z.data(), walls.psi.data(),
                                          walls.size(), k, px, py, pz, boundary_sum, unused);
        if (body)
            add_density_over_set<Kernels>(sets.grid, *sets.body_cells, body->x.data(),
                                          body->y.data(), body->z.data(), body->psi.data(),
                                          body->size(), k, px, py, pz, boundary_sum, unused);
        target.density[b] = fluid.mass * fluid_sum + boundary_sum;
    }
}

void BoundaryDensityBlock(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, BoundaryParticles& target,
                          const float* wall_share, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        boundary_density_block<decltype(kernels)>(sets, params, fluid, target, wall_share, begin,
                                                  end);
    });
}

// Everything the force sums of one particle i need about i.
struct ForceParticle {
    float x, y, z, vx, vy, vz;
    float rho;
    float p_over_rho2;
};

// Per-pair constants of the force sums (see accelerate() in wcsph_stages.cpp for each term).
struct ForceConstants {
    float m, mu, rho0;
    float alpha_hc2;  // artificial viscosity 2 alpha h_s c, with h_s = h / 2
    float eps_h2;     // 0.01 h^2
    float r2_min;     // pairs closer than this have no direction and are skipped
    bool artificial, tension, wall_no_slip, body_no_slip;
};

// The accumulated sums: acceleration (pressure + viscosity) and the colour field's gradient
// and Laplacian (surface tension), each one float per lane.
template <class D>
struct ForceSums {
    using V = hn::Vec<D>;
    V ax, ay, az, nx, ny, nz, lap;
    explicit ForceSums(D d) : ax(hn::Zero(d)), ay(ax), az(ax), nx(ax), ny(ax), nz(ax), lap(ax) {}
    void add_to(D d, float out[7]) const {
        const V all[7] = {ax, ay, az, nx, ny, nz, lap};
        for (int c = 0; c < 7; ++c) out[c] += hn::GetLane(hn::SumOfLanes(d, all[c]));
    }
};

// Fluid neighbours: pressure, viscosity, artificial viscosity, colour field.
template <class Kernels>
HWY_INLINE void add_fluid_forces(const NeighbourSets& sets, const KernelConstants& kc,
                                 const ForceConstants& c, const FluidState& fluid,
                                 const ForceParticle& pi, float out[7]) {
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
        const KernelVectors<decltype(d)> k(d, kc);
        const V vxi = hn::Set(d, pi.vx), vyi = hn::Set(d, pi.vy), vzi = hn::Set(d, pi.vz);
        const V rhoi = hn::Set(d, pi.rho);
        const V pi_over_rho2 = hn::Set(d, pi.p_over_rho2);
        const V minus_m = hn::Set(d, -c.m);
        const V visc_i = hn::Set(d, c.m * c.mu * kc.visc_lap / pi.rho);  // times (h - r)/rho_j
        const V m_alpha_hc2 = hn::Set(d, c.m * c.alpha_hc2);
        const V eps_h2 = hn::Set(d, c.eps_h2);
        const V m = hn::Set(d, c.m);
        const V three_h2 = hn::Set(d, 3.0f * kc.h2), seven = hn::Set(d, 7.0f);
        ForceSums<decltype(d)> s(d);
        for_each_pair_vector(
            d, k, sets.grid, sets.fluid_cells, x, y, z, pi.x, pi.y, pi.z, c.r2_min,
            [&](size_t j, auto pair, V dx, V dy, V dz, V r2, V r, V inv_r) {
                const V rhoj = hn::LoadU(d, rho + j);
                const V inv_rhoj = reciprocal(d, rhoj);
                const V grad = Kernels::grad_over_r(k, r, inv_r);
                // Pressure: a_i -= m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij.
                const V pj_over_rho2 = hn::Mul(hn::LoadU(d, p + j), hn::Mul(inv_rhoj, inv_rhoj));
                V f = hn::Mul(minus_m, hn::Mul(hn::Add(pi_over_rho2, pj_over_rho2), grad));
                const V dvx = hn::Sub(vxi, hn::LoadU(d, vx + j));
                const V dvy = hn::Sub(vyi, hn::LoadU(d, vy + j));
                const V dvz = hn::Sub(vzi, hn::LoadU(d, vz + j));
                // Artificial viscosity between approaching particles: a_i -= m Pi_ij grad W_ij.
                if (c.artificial) {
                    const V approach = hn::MulAdd(dvx, dx, hn::MulAdd(dvy, dy, hn::Mul(dvz, dz)));
                    const V fa =
                        hn::Mul(hn::Mul(hn::Mul(m_alpha_hc2, approach), grad),
                                reciprocal(d, hn::Mul(hn::Add(rhoi, rhoj), hn::Add(r2, eps_h2))));
                    f = hn::Add(f, hn::IfThenElseZero(hn::Lt(approach, k.zero), fa));
                }
                f = hn::IfThenElseZero(pair, f);
                s.ax = hn::MulAdd(f, dx, s.ax);
                s.ay = hn::MulAdd(f, dy, s.ay);
                s.az = hn::MulAdd(f, dz, s.az);
                // Viscosity: a_i += m mu / (rho_i rho_j) (u_j - u_i) lap W_ij.
                const V fv =
                    hn::IfThenElseZero(pair, hn::Mul(visc_i, hn::Mul(hn::Sub(k.h, r), inv_rhoj)));
                s.ax = hn::NegMulAdd(fv, dvx, s.ax);
                s.ay = hn::NegMulAdd(fv, dvy, s.ay);
                s.az = hn::NegMulAdd(fv, dvz, s.az);
                if (c.tension) {
                    const V vj = hn::IfThenElseZero(pair, hn::Mul(m, inv_rhoj));
                    const V dd = hn::Sub(k.h2, r2);
                    const V g = hn::Mul(vj, hn::Mul(k.poly6_grad, hn::Mul(dd, dd)));
                    s.nx = hn::MulAdd(g, dx, s.nx);
                    s.ny = hn::MulAdd(g, dy, s.ny);
                    s.nz = hn::MulAdd(g, dz, s.nz);
                    const V lap =
                        hn::Mul(hn::Mul(k.poly6_grad, dd), hn::NegMulAdd(seven, r2, three_h2));
                    s.lap = hn::MulAdd(vj, lap, s.lap);
                }
            });
        s.add_to(d, out);
    });
}

// Boundary neighbours (walls, or bodies with their surface velocity): the symmetric pressure
// term with the boundary's own density and pressure, and the no-slip viscous term.
template <class Kernels>
HWY_INLINE void add_boundary_forces(const GridGeometry& grid, const CellRanges& cells,
                                    const BoundaryParticles& b, const float* bvx, const float* bvy,
                                    const float* bvz, bool no_slip, const KernelConstants& kc,
                                    const ForceConstants& c, const ForceParticle& pi,
                                    float out[7]) {
    const float* x = b.x.data();
    const float* y = b.y.data();
    const float* z = b.z.data();
    const float* psi = b.psi.data();
    const float* pb = b.pressure.data();
    const float* rhob = b.density.data();
    with_lanes_for(b.size(), [&](auto d) {
        using V = hn::Vec<decltype(d)>;
        const KernelVectors<decltype(d)> k(d, kc);
        const V vxi = hn::Set(d, pi.vx), vyi = hn::Set(d, pi.vy), vzi = hn::Set(d, pi.vz);
        const V pi_over_rho2 = hn::Set(d, pi.p_over_rho2);
        const V visc_i = hn::Set(d, c.mu / (pi.rho * c.rho0) * kc.visc_lap);  // times psi (h - r)
        ForceSums<decltype(d)> s(d);
        for_each_pair_vector(
            d, k, grid, cells, x, y, z, pi.x, pi.y, pi.z, c.r2_min,
            [&](size_t j, auto pair, V dx, V dy, V dz, V, V r, V inv_r) {
                const V psib = hn::LoadU(d, psi + j);
                const V inv_rhob = reciprocal(d, hn::LoadU(d, rhob + j));
                const V pb_over_rho2 = hn::Mul(hn::LoadU(d, pb + j), hn::Mul(inv_rhob, inv_rhob));
                // a_i += -psi_b (p_i/rho_i^2 + p_b/rho_b^2) grad W_ib (boundary_terms.hpp).
                const V f = hn::IfThenElseZero(
                    pair, hn::Neg(hn::Mul(psib, hn::Mul(hn::Add(pi_over_rho2, pb_over_rho2),
                                                        Kernels::grad_over_r(k, r, inv_r)))));
                s.ax = hn::MulAdd(f, dx, s.ax);
                s.ay = hn::MulAdd(f, dy, s.ay);
                s.az = hn::MulAdd(f, dz, s.az);
                if (no_slip) {
                    // a_i -= psi_b mu / (rho_i rho0) lap W_ib (u_i - u_b).
                    const V fv =
                        hn::IfThenElseZero(pair, hn::Mul(visc_i, hn::Mul(psib, hn::Sub(k.h, r))));
                    V ux = vxi, uy = vyi, uz = vzi;
                    if (bvx) {
                        ux = hn::Sub(ux, hn::LoadU(d, bvx + j));
                        uy = hn::Sub(uy, hn::LoadU(d, bvy + j));
                        uz = hn::Sub(uz, hn::LoadU(d, bvz + j));
                    }
                    s.ax = hn::NegMulAdd(fv, ux, s.ax);
                    s.ay = hn::NegMulAdd(fv, uy, s.ay);
                    s.az = hn::NegMulAdd(fv, uz, s.az);
                }
            });
        s.add_to(d, out);
    });
}

template <class Kernels>
void accelerate_block(const NeighbourSets& sets, const FluidParams& params, bool pressure,
                      FluidState& fluid, size_t begin, size_t end) {
    const KernelConstants& k = params.kernel;
    ForceConstants c;
    c.m = fluid.mass;
    c.mu = params.viscosity;
    c.rho0 = params.rest_density;
    c.alpha_hc2 = params.artificial_viscosity * k.h * params.speed_of_sound;
    c.artificial = c.alpha_hc2 > 0.0f;
    c.eps_h2 = 0.01f * k.h2;
    c.r2_min = 1e-12f * k.h2;
    c.tension = params.surface_tension > 0.0f;
    c.wall_no_slip = params.no_slip;
    c.body_no_slip = sets.body_no_slip;
    const float sigma = params.surface_tension;
    const float threshold2 = params.surface_threshold * params.surface_threshold;
    const BodyBoundary* body = sets.has_bodies() ? sets.bodies : nullptr;
    for (size_t i = begin; i < end; ++i) {
        ForceParticle pi;
        pi.x = fluid.x[i], pi.y = fluid.y[i], pi.z = fluid.z[i];
        pi.vx = fluid.vx[i], pi.vy = fluid.vy[i], pi.vz = fluid.vz[i];
        pi.rho = fluid.density[i];
        pi.p_over_rho2 = fluid.pressure[i] / (pi.rho * pi.rho);
        // ax, ay, az, colour gradient nx, ny, nz, colour Laplacian (with i's own term).
        float s[7] = {0, 0, 0, 0, 0, 0, c.tension ? (c.m / pi.rho) * k.poly6_laplacian(0.0f) : 0};
        add_fluid_forces<Kernels>(sets, k, c, fluid, pi, s);
        if (pressure || c.wall_no_slip)
            add_boundary_forces<Kernels>(sets.grid, sets.boundary_cells, sets.boundary, nullptr,
                                         nullptr, nullptr, c.wall_no_slip, k, c, pi, s);
        if (body && (pressure || c.body_no_slip))
            add_boundary_forces<Kernels>(sets.grid, *sets.body_cells, body->particles,
                                         body->vx.data(), body->vy.data(), body->vz.data(),
                                         c.body_no_slip, k, c, pi, s);
        float asx = 0.0f, asy = 0.0f, asz = 0.0f;
        if (c.tension) {
            // Müller et al. 2003, eq. 19: f = -sigma lap(c) n/|n| where |n| > threshold.
            const float n2 = s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
            if (n2 > threshold2 && n2 > 0.0f) {
                const float f = -sigma * s[6] / (std::sqrt(n2) * pi.rho);
                asx = f * s[3], asy = f * s[4], asz = f * s[5];
            }
        }
        fluid.ax[i] = s[0] + asx + params.gravity.x;
        fluid.ay[i] = s[1] + asy + params.gravity.y;
        fluid.az[i] = s[2] + asz + params.gravity.z;
    }
}

void AccelerateBlock(const NeighbourSets& sets, const FluidParams& params, bool pressure,
                     FluidState& fluid, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        accelerate_block<decltype(kernels)>(sets, params, pressure, fluid, begin, end);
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

HWY_EXPORT(DensityBlock);
HWY_EXPORT(BoundaryDensityBlock);
HWY_EXPORT(AccelerateBlock);
HWY_EXPORT(DispatchedTarget);

int64_t simd_dispatched_target() {
    return HWY_DYNAMIC_DISPATCH(DispatchedTarget)();
}

void simd_sum_density(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid) {
    simd_dispatched_target();  // chooses the target once, before threads dispatch
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(DensityBlock)(sets, params, fluid, begin, end);
    });
}

void simd_sum_boundary_density(const NeighbourSets& sets, const FluidParams& params,
                               const FluidState& fluid, BoundaryParticles& target,
                               const float* wall_share) {
    simd_dispatched_target();
    for_each_particle_block(target.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(BoundaryDensityBlock)
        (sets, params, fluid, target, wall_share, begin, end);
    });
}

void simd_accelerate(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                     bool pressure) {
    simd_dispatched_target();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(AccelerateBlock)(sets, params, pressure, fluid, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
