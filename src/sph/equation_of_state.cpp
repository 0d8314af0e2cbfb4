#include "sph/equation_of_state.hpp"

#include <algorithm>
#include <cmath>

namespace buoy {

void pressures_from_densities(const FluidParams& params, const float* __restrict density,
                              float* __restrict pressure, size_t begin, size_t end) {
    const float rho0 = params.rest_density;
    const float inv_rho0 = 1.0f / rho0;
    if (params.eos == EquationOfState::Tait) {
        const float b = params.tait_b, gamma = params.tait_gamma;
        if (gamma == 7.0f) {
            // The usual exponent by multiplication: a tenth of powf.
            for (size_t i = begin; i < end; ++i) {
                const float x = density[i] * inv_rho0, x2 = x * x, x4 = x2 * x2;
                pressure[i] = std::max(0.0f, b * (x4 * x2 * x - 1.0f));
            }
        } else {
            for (size_t i = begin; i < end; ++i)
                pressure[i] = std::max(0.0f, b * (std::pow(density[i] * inv_rho0, gamma) - 1.0f));
        }
    } else {
        const float k = params.stiffness;
        for (size_t i = begin; i < end; ++i) pressure[i] = std::max(0.0f, k * (density[i] - rho0));
    }
}

}  // namespace buoy
