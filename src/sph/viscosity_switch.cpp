#include "sph/viscosity_switch.hpp"

namespace buoy {

void advance_viscosity_switch(const FluidParams& params, float dt, const float* density_rate,
                              const float* density, float* alpha, size_t n) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < long(n); ++i)
        alpha[i] = advanced_switch_alpha(params, dt, density_rate[i], density[i], alpha[i]);
}

}  // namespace buoy
