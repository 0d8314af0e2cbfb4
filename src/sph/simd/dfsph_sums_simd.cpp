// SIMD versions of the DFSPH neighbour passes of sph/dfsph_stages.cpp (the scalar reference
// and its sources): the factor alpha, the density rate and the pressure impulses, compiled
// once per Highway target and dispatched at run time like the WCSPH sums.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/simd/dfsph_sums_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "sph/simd/dfsph_sums_simd.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace buoy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Calls visit(j, pair, gx, gy, gz) for the vectors of candidates of one set around p, with
// (gx, gy, gz) = grad W(p - x_j) in the lanes of `pair` (the candidates within h, not closer
// than r2_min) and zero elsewhere.
template <class Kernels, class D, class Visit>
HWY_INLINE void for_each_gradient_vector(D d, const KernelVectors<D>& k, const GridGeometry& g,
                                         const CellRanges& cells, const float* x, const float* y,
                                         const float* z, float px, float py, float pz, float r2_min,
                                         Visit&& visit) {
    using V = hn::Vec<D>;
    for_each_pair_vector(
        d, k, g, cells, x, y, z, px, py, pz, r2_min,
        [&](size_t j, auto pair, V dx, V dy, V dz, V, V r, V inv_r) {
            const V grad = hn::IfThenElseZero(pair, Kernels::grad_over_r(k, r, inv_r));
            visit(j, pair, hn::Mul(grad, dx), hn::Mul(grad, dy), hn::Mul(grad, dz));
        });
}

template <class D>
HWY_INLINE float sum_lanes(D d, hn::Vec<D> v) {
    return hn::GetLane(hn::SumOfLanes(d, v));
}

// Calls f(d, set) for the fluid and then each boundary set (walls, bodies) around a particle,
// f(d, ...) with full vectors or one lane depending on the set's size.
struct SetRef {
    const CellRanges* cells;
    const float *x, *y, *z, *psi, *ux, *uy, *uz;  // psi etc. null for the fluid
    size_t size;
};

template <class F>
HWY_INLINE void for_each_boundary_set(const NeighbourSets& sets, F&& f) {
    const BoundaryParticles& w = sets.boundary;
    f(SetRef{&sets.boundary_cells, w.x.data(), w.y.data(), w.z.data(), w.psi.data(), nullptr,
             nullptr, nullptr, w.size()});
    if (sets.has_bodies()) {
        const BodyBoundary& b = *sets.bodies;
        const BoundaryParticles& q = b.particles;
        f(SetRef{sets.body_cells, q.x.data(), q.y.data(), q.z.data(), q.psi.data(), b.vx.data(),
                 b.vy.data(), b.vz.data(), q.size()});
    }
}

// Adds sum_b psi_b grad W(p - x_b) over the walls' and bodies' particles to out.
template <class Kernels>
HWY_INLINE void add_boundary_gradients(const NeighbourSets& sets, const KernelConstants& kc,
                                       float px, float py, float pz, float r2_min, float out[3]) {
    for_each_boundary_set(sets, [&](const SetRef& set) {
        with_lanes_for(set.size, [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V sx = hn::Zero(d), sy = sx, sz = sx;
            for_each_gradient_vector<Kernels>(
                d, k, sets.grid, *set.cells, set.x, set.y, set.z, px, py, pz, r2_min,
                [&](size_t j, auto, V gx, V gy, V gz) {
                    const V psi = hn::LoadU(d, set.psi + j);
                    sx = hn::MulAdd(psi, gx, sx), sy = hn::MulAdd(psi, gy, sy);
                    sz = hn::MulAdd(psi, gz, sz);
                });
            out[0] += sum_lanes(d, sx), out[1] += sum_lanes(d, sy), out[2] += sum_lanes(d, sz);
        });
    });
}

template <class Kernels>
void factor_block(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                  float* alpha, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float m = fluid.mass, r2_min = 1e-12f * kc.h2;
    for (size_t i = begin; i < end; ++i) {
        float g[3] = {0, 0, 0}, squares = 0.0f;
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            V sx = hn::Zero(d), sy = sx, sz = sx, sq = sx;
            for_each_gradient_vector<Kernels>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                fluid.x[i], fluid.y[i], fluid.z[i], r2_min, [&](size_t, auto, V gx, V gy, V gz) {
                    sx = hn::Add(sx, gx), sy = hn::Add(sy, gy), sz = hn::Add(sz, gz);
                    sq = hn::MulAdd(gx, gx, hn::MulAdd(gy, gy, hn::MulAdd(gz, gz, sq)));
                });
            g[0] += m * sum_lanes(d, sx), g[1] += m * sum_lanes(d, sy),
                g[2] += m * sum_lanes(d, sz);
            squares += m * m * sum_lanes(d, sq);
        });
        add_boundary_gradients<Kernels>(sets, kc, fluid.x[i], fluid.y[i], fluid.z[i], r2_min, g);
        const float denominator = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + squares;
        alpha[i] = denominator > 0.0f ? 1.0f / denominator : 0.0f;
    }
}

template <class Kernels>
void rate_block(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                float* rate, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float m = fluid.mass, r2_min = 1e-12f * kc.h2;
    for (size_t i = begin; i < end; ++i) {
        float sum = 0.0f;
        const float vxi = fluid.vx[i], vyi = fluid.vy[i], vzi = fluid.vz[i];
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V ux = hn::Set(d, vxi), uy = hn::Set(d, vyi), uz = hn::Set(d, vzi);
            V acc = hn::Zero(d);
            for_each_gradient_vector<Kernels>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                fluid.x[i], fluid.y[i], fluid.z[i], r2_min, [&](size_t j, auto, V gx, V gy, V gz) {
                    const V dvx = hn::Sub(ux, hn::LoadU(d, fluid.vx.data() + j));
                    const V dvy = hn::Sub(uy, hn::LoadU(d, fluid.vy.data() + j));
                    const V dvz = hn::Sub(uz, hn::LoadU(d, fluid.vz.data() + j));
                    acc = hn::MulAdd(dvx, gx, hn::MulAdd(dvy, gy, hn::MulAdd(dvz, gz, acc)));
                });
            sum += m * sum_lanes(d, acc);
        });
        for_each_boundary_set(sets, [&](const SetRef& set) {
            with_lanes_for(set.size, [&](auto d) {
                using V = hn::Vec<decltype(d)>;
                const KernelVectors<decltype(d)> k(d, kc);
                const V ux = hn::Set(d, vxi), uy = hn::Set(d, vyi), uz = hn::Set(d, vzi);
                V acc = hn::Zero(d);
                for_each_gradient_vector<Kernels>(
                    d, k, sets.grid, *set.cells, set.x, set.y, set.z, fluid.x[i], fluid.y[i],
                    fluid.z[i], r2_min, [&](size_t j, auto, V gx, V gy, V gz) {
                        V dvx = ux, dvy = uy, dvz = uz;
                        if (set.ux) {
                            dvx = hn::Sub(dvx, hn::LoadU(d, set.ux + j));
                            dvy = hn::Sub(dvy, hn::LoadU(d, set.uy + j));
                            dvz = hn::Sub(dvz, hn::LoadU(d, set.uz + j));
                        }
                        const V dot = hn::MulAdd(dvx, gx, hn::MulAdd(dvy, gy, hn::Mul(dvz, gz)));
                        acc = hn::MulAdd(hn::LoadU(d, set.psi + j), dot, acc);
                    });
                sum += sum_lanes(d, acc);
            });
        });
        rate[i] = sum;
    }
}

template <class Kernels>
void impulse_block(const NeighbourSets& sets, const FluidParams& params, float dt,
                   const float* kappa, FluidState& fluid, size_t begin, size_t end) {
    const KernelConstants& kc = params.kernel;
    const float m = fluid.mass, r2_min = 1e-12f * kc.h2;
    for (size_t i = begin; i < end; ++i) {
        float s[3] = {0, 0, 0};
        const float ki = kappa[i];
        with_lanes_for(fluid.size(), [&](auto d) {
            using V = hn::Vec<decltype(d)>;
            const KernelVectors<decltype(d)> k(d, kc);
            const V vki = hn::Set(d, ki);
            V sx = hn::Zero(d), sy = sx, sz = sx;
            for_each_gradient_vector<Kernels>(
                d, k, sets.grid, sets.fluid_cells, fluid.x.data(), fluid.y.data(), fluid.z.data(),
                fluid.x[i], fluid.y[i], fluid.z[i], r2_min, [&](size_t j, auto, V gx, V gy, V gz) {
                    const V f = hn::Add(vki, hn::LoadU(d, kappa + j));
                    sx = hn::MulAdd(f, gx, sx), sy = hn::MulAdd(f, gy, sy);
                    sz = hn::MulAdd(f, gz, sz);
                });
            s[0] += m * sum_lanes(d, sx), s[1] += m * sum_lanes(d, sy),
                s[2] += m * sum_lanes(d, sz);
        });
        // The boundary mirrors kappa_i (sph/dfsph_stages.cpp).
        float b[3] = {0, 0, 0};
        add_boundary_gradients<Kernels>(sets, kc, fluid.x[i], fluid.y[i], fluid.z[i], r2_min, b);
        s[0] += ki * b[0], s[1] += ki * b[1], s[2] += ki * b[2];
        fluid.vx[i] -= dt * s[0], fluid.vy[i] -= dt * s[1], fluid.vz[i] -= dt * s[2];
    }
}

void FactorBlock(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
                 float* alpha, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        factor_block<decltype(kernels)>(sets, params, fluid, alpha, begin, end);
    });
}

void RateBlock(const NeighbourSets& sets, const FluidParams& params, const FluidState& fluid,
               float* rate, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        rate_block<decltype(kernels)>(sets, params, fluid, rate, begin, end);
    });
}

void ImpulseBlock(const NeighbourSets& sets, const FluidParams& params, float dt,
                  const float* kappa, FluidState& fluid, size_t begin, size_t end) {
    with_simd_kernels(params.kernel_pair, [&](auto kernels) {
        impulse_block<decltype(kernels)>(sets, params, dt, kappa, fluid, begin, end);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace buoy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace buoy {

HWY_EXPORT(FactorBlock);
HWY_EXPORT(RateBlock);
HWY_EXPORT(ImpulseBlock);

void simd_dfsph_factor(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* alpha) {
    simd_dispatched_target();  // chooses the target once, before threads dispatch
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(FactorBlock)(sets, params, fluid, alpha, begin, end);
    });
}

void simd_density_rate(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* rate) {
    simd_dispatched_target();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(RateBlock)(sets, params, fluid, rate, begin, end);
    });
}

void simd_pressure_impulses(const NeighbourSets& sets, const FluidParams& params, float dt,
                            const float* kappa, FluidState& fluid) {
    simd_dispatched_target();
    for_each_particle_block(fluid.size(), [&](size_t begin, size_t end) {
        HWY_DYNAMIC_DISPATCH(ImpulseBlock)(sets, params, dt, kappa, fluid, begin, end);
    });
}

}  // namespace buoy
#endif  // HWY_ONCE
