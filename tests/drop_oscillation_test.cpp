// Surface tension against Rayleigh's oscillating drop. A weightless drop of radius R swinging
// in its l = 2 mode (prolate, then oblate) has the angular frequency
//   omega^2 = l (l - 1) (l + 2) sigma / (rho R^3) = 8 sigma / (rho R^3)
// (Rayleigh 1879; Lamb 1932, Hydrodynamics, section 275). Viscosity damps the mode at the rate
// (l - 1) (2 l + 1) nu / R^2 = 5 nu / R^2 (Lamb, section 355).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "validation_support.hpp"

namespace buoy {
namespace {

// The drop: an ellipsoid of radius R = 12 mm's volume, 1.1 times as long along x as R and
// 1 / sqrt(1.1) across, at rest, with CSF surface tension (otherwise default settings: WCSPH,
// with CSF the continuity density), spacing 1.5 mm (2,130 particles, R / s = 8), no gravity,
// mu = 0.02 Pa s: the mode's viscous damping 5 nu / R^2 = 0.69 per second takes its swing
// down by 22 to 30 % over three periods and moves the frequency by under 0.1 %. Surface
// tension swings it about the sphere in its l = 2 mode.
constexpr double kRadius = 0.012, kStretch = 1.1, kSpacing = 0.0015;

std::string drop_scene(double sigma, const char* method) {
    const double a = kRadius * kStretch, b = kRadius / std::sqrt(kStretch);
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"method": "%s", "particle_spacing": %g, "viscosity": 0.02, "gravity": [0, 0, 0],
                 "surface_tension": {"model": "csf", "sigma": %g}},
      "container": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.04]},
      "fluid": [{"ellipsoid": {"centre": [0.02, 0.02, 0.02], "radii": [%.6f, %.6f, %.6f]}}]})",
                  method, kSpacing, sigma, a, b, b);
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
    double rayleigh = 0.0;     // Rayleigh's period [s]
    double radius = 0.0;       // of the particles' volume [m]
    double first_swing = 0.0;  // the largest |elongation| of the first and the last half period
    double last_swing = 0.0;
    double farthest = 0.0;  // the largest distance of a particle from the centroid at the end
    testing::Oscillation swing;
};

// The period from the elongation's crossings of zero over 3.5 of Rayleigh's periods, sampled
// every hundredth of one.
DropResult oscillate(double sigma, const char* method = "wcsph") {
    Simulation w = testing::world_from(drop_scene(sigma, method));
    const double volume = double(w.fluid().size()) * std::pow(kSpacing, 3);
    DropResult out;
    out.radius = std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
    const double rho = w.params().rest_density;
    out.rayleigh =
        2.0 * std::numbers::pi / std::sqrt(8.0 * sigma / (rho * std::pow(out.radius, 3)));
    std::vector<double> times{0.0}, shape{elongation(w.fluid())};
    for (int k = 1; k <= 350; ++k) {
        testing::run_until(w, k * out.rayleigh / 100.0);
        times.push_back(w.time()), shape.push_back(elongation(w.fluid()));
    }
    out.swing = testing::measure_oscillation(times, shape, 0.0);
    const auto& c = out.swing.crossings;
    for (size_t k = 0; k < times.size() && !c.empty(); ++k) {
        if (times[k] < c.front()) out.first_swing = std::max(out.first_swing, std::abs(shape[k]));
        if (c.size() > 1 && times[k] > c[c.size() - 2] && times[k] < c.back())
            out.last_swing = std::max(out.last_swing, std::abs(shape[k]));
    }
    const FluidState& f = w.fluid();
    const auto centre = testing::centroid(f);
    for (size_t i = 0; i < f.size(); ++i)
        out.farthest =
            std::max(out.farthest, std::sqrt((f.x[i] - centre[0]) * (f.x[i] - centre[0]) +
                                             (f.y[i] - centre[1]) * (f.y[i] - centre[1]) +
                                             (f.z[i] - centre[2]) * (f.z[i] - centre[2])));
    return out;
}

// CSF under WCSPH: the drop swings at Rayleigh's frequency within 10 % over three periods, for
// two tensions; it decays by less than half over them, and holds together.
TEST(DropOscillation, CsfPeriodWithinTenPercentOfRayleigh) {
    for (const double sigma : {0.3, 0.6}) {
        const DropResult r = oscillate(sigma);
        std::printf(
            "sigma %.2f N/m: period %.4f s over %d half periods (Rayleigh %.4f s, %+.1f %%); "
            "swing %.3g m^2 first, %.3g last; farthest particle %.2f R\n",
            sigma, r.swing.period, r.swing.half_periods, r.rayleigh,
            100.0 * (r.swing.period / r.rayleigh - 1.0), r.first_swing, r.last_swing,
            r.farthest / r.radius);
        EXPECT_GE(r.swing.half_periods, 6) << "sigma = " << sigma;
        EXPECT_NEAR(r.swing.period, r.rayleigh, 0.10 * r.rayleigh) << "sigma = " << sigma;
        EXPECT_GT(r.last_swing, 0.5 * r.first_swing) << "sigma = " << sigma;
        EXPECT_LT(r.farthest, 1.5 * r.radius) << "sigma = " << sigma;
    }
}

// Known gap: under DFSPH (its pressure from the solvers, summed density) the same drop holds
// together and swings, but fast: its period is 9.3 to 11.3 % short of Rayleigh's over the two
// tensions and the SIMD paths, where the test above asks for 10 %; the band holds the shorter
// of the two within 8 to 14 % short, the drop within 1.5 R (docs/validation.md has the
// figures). Once every path is within 10 %, both tensions belong in the test above.
TEST(DropOscillation, CsfUnderDfsphKnownGap) {
    double most_short = 0.0;
    for (const double sigma : {0.3, 0.6}) {
        const DropResult r = oscillate(sigma, "dfsph");
        const double short_by = 1.0 - r.swing.period / r.rayleigh;
        std::printf(
            "DFSPH, sigma %.2f N/m: period %.4f s over %d half periods (Rayleigh %.4f s, %+.1f "
            "%%; target within 10 %%); swing %.3g m^2 first, %.3g last; farthest particle %.2f "
            "R\n",
            sigma, r.swing.period, r.swing.half_periods, r.rayleigh, -100.0 * short_by,
            r.first_swing, r.last_swing, r.farthest / r.radius);
        most_short = std::max(most_short, short_by);
        EXPECT_GE(r.swing.half_periods, 6) << "sigma = " << sigma;
        EXPECT_LT(r.farthest, 1.5 * r.radius) << "sigma = " << sigma;
    }
    EXPECT_GT(most_short, 0.08);
    EXPECT_LT(most_short, 0.14);
}

}  // namespace
}  // namespace buoy
