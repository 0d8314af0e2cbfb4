// Surface tension against Rayleigh's oscillating drop. A weightless drop of radius R swinging
// in its l = 2 mode (prolate, then oblate) has the angular frequency
//   omega^2 = l (l - 1) (l + 2) sigma / (rho R^3) = 8 sigma / (rho R^3)
// (Rayleigh 1879; Lamb 1932, Hydrodynamics, section 275). Viscosity damps the mode at the rate
// (l - 1) (2 l + 1) nu / R^2 = 5 nu / R^2 (Lamb, section 355): 0.41 per second here, which
// moves the frequency by under 0.1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "validation_support.hpp"

namespace buoy {
namespace {

// The drop: a box of the volume of a 40 mm cube, 1.2 times as long along x as across, at rest;
// spacing 2 mm (7,776 particles, R / s = 12.3), mu = 0.05 Pa s, no gravity. Surface tension
// rounds it; it then swings about the sphere in mostly its l = 2 mode.
constexpr double kSide = 0.04, kStretch = 1.2;

std::string drop_scene(double sigma) {
    const double lx = kSide * kStretch, ly = kSide / std::sqrt(kStretch);
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"particle_spacing": 0.002, "speed_of_sound": 10, "viscosity": 0.05,
                 "gravity": [0, 0, 0], "surface_tension": %g},
      "container": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]},
      "fluid": [{"box": {"min": [%.6f, %.6f, %.6f], "max": [%.6f, %.6f, %.6f]}}]})",
                  sigma, 0.1 - lx / 2, 0.1 - ly / 2, 0.1 - ly / 2, 0.1 + lx / 2, 0.1 + ly / 2,
                  0.1 + ly / 2);
    return json;
}

// The drop's shape: the mean over its particles of dx^2 - (dy^2 + dz^2) / 2 about its centroid
// (positive while it is long along x, 0 for a sphere).
double elongation(const FluidState& f) {
    const auto c = testing::centroid(f);
    double q = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const double dx = f.x[i] - c[0], dy = f.y[i] - c[1], dz = f.z[i] - c[2];
        q += dx * dx - 0.5 * (dy * dy + dz * dz);
    }
    return q / double(f.size());
}

struct DropResult {
    double rayleigh = 0.0;  // Rayleigh's period [s]
    testing::Oscillation swing;
};

// The period from the elongation's crossings of zero, from its first (the box's corners must
// round off before the drop swings as a whole) over four of Rayleigh's periods.
DropResult oscillate(double sigma) {
    Simulation w = testing::world_from(drop_scene(sigma));
    // The radius of the particles' volume (the lattice fills a little less than the box).
    const double volume = double(w.fluid().size()) * std::pow(double(w.params().spacing), 3);
    const double radius = std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
    DropResult out;
    const double rho = w.params().rest_density;
    out.rayleigh = 2.0 * std::numbers::pi / std::sqrt(8.0 * sigma / (rho * std::pow(radius, 3)));
    const double sample = out.rayleigh / 100.0;
    double t = 0.0;
    while (elongation(w.fluid()) > 0.0 && t < 2.0 * out.rayleigh)
        testing::run_until(w, t += sample);
    std::vector<double> times, shape;
    for (const double end = t + 4.0 * out.rayleigh; t <= end; t += sample) {
        testing::run_until(w, t);
        times.push_back(w.time()), shape.push_back(elongation(w.fluid()));
    }
    out.swing = testing::measure_oscillation(times, shape, 0.0);
    return out;
}

// The drop swings at Rayleigh's frequency within 10 %, for a weak and a strong tension. Not met
// by Müller's colour-field force (docs/validation.md, "Surface tension": the period 52 % and
// 25 % long); run it with --gtest_also_run_disabled_tests.
TEST(DropOscillation, DISABLED_PeriodWithinTenPercentOfRayleigh) {
    for (const double sigma : {0.1, 0.4}) {
        const DropResult r = oscillate(sigma);
        std::printf(
            "sigma %.2f N/m: period %.4f s over %d half periods (Rayleigh %.4f s, %+.1f %%), "
            "largest elongation %.3g m^2\n",
            sigma, r.swing.period, r.swing.half_periods, r.rayleigh,
            100.0 * (r.swing.period / r.rayleigh - 1.0), r.swing.amplitude);
        EXPECT_GE(r.swing.half_periods, 4) << "sigma = " << sigma;
        EXPECT_NEAR(r.swing.period, r.rayleigh, 0.10 * r.rayleigh) << "sigma = " << sigma;
    }
}

}  // namespace
}  // namespace buoy
