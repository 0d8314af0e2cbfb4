#pragma once
// The kernel that sums density and the kernel whose gradient drives pressure, as a pair.
//
// SPH conserves energy only when the pressure force is the gradient of the same kernel that
// sums the density (the variational derivation, Price 2012 sec. 3; Monaghan 2005 sec. 3):
// then -dE/dx_i is exactly the pressure acceleration. Müller et al. 2003 sum density with
// Poly6 and take the pressure gradient of Spiky; that pair is not a gradient of anything, and
// with a stiff (Tait) fluid it pumps energy in: a still tank at rest gains about 3 J/kg in
// 0.3 s and boils (docs/validation.md). So the pairs offered are:
//   "cubic"       cubic spline for both (the default; SPlisHSPlasH's choice),
//   "spiky"       Spiky for both: keeps the design's Spiky pressure gradient, consistent,
//   "poly6-spiky" Müller et al. 2003 as published, for comparison.
#include <cmath>

#include "buoy/scene.hpp"
#include "sph/kernels.hpp"

namespace buoy {

// W(r) for the density sum, given r^2.
// GradOverR(r) = W'(r) / r of the pressure kernel (negative), so grad W = GradOverR * r_vec.
struct CubicPairKernels {
    static float density(const KernelConstants& k, float r2) { return k.cubic_w(std::sqrt(r2)); }
    static float grad_over_r(const KernelConstants& k, float r) { return k.cubic_dw(r) / r; }
};
struct SpikyPairKernels {
    static float density(const KernelConstants& k, float r2) { return k.spiky_w(std::sqrt(r2)); }
    static float grad_over_r(const KernelConstants& k, float r) {
        return k.spiky_grad_magnitude(r) / r;
    }
};
struct Poly6SpikyPairKernels {
    static float density(const KernelConstants& k, float r2) { return k.poly6_w(r2); }
    static float grad_over_r(const KernelConstants& k, float r) {
        return k.spiky_grad_magnitude(r) / r;
    }
};

// Calls f(Kernels{}) with the policy type of the pair: one branch per stage, not per pair.
template <class F>
decltype(auto) with_kernel_pair(KernelPair pair, F&& f) {
    switch (pair) {
        case KernelPair::Spiky:
            return f(SpikyPairKernels{});
        case KernelPair::Poly6Spiky:
            return f(Poly6SpikyPairKernels{});
        case KernelPair::Cubic:
            break;
    }
    return f(CubicPairKernels{});
}

}  // namespace buoy
