// Sloshing in a shaken tank against linear wave theory. A quasi-2D rectangular tank of length
// L, filled to depth h, is shaken along x for one period, then left still; the water keeps
// sloshing in its first mode, whose frequency linear potential theory gives as
//   omega_1^2 = g k tanh(k h),  k = pi / L
// (Lamb 1932, Hydrodynamics, ch. IX; Faltinsen & Timokha 2009, Sloshing, ch. 4). The
// period is read from the fluid's centre of mass, which the first mode moves most (the odd
// modes above it shift it by 1/n^2 as much) and which averages out the surface's particle noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "validation_support.hpp"

namespace buoy {
namespace {

constexpr double kLength = 0.4, kDepth = 0.12, kGravity = 9.81;

// 40 x 12 x 4 particles (spacing 10 mm, 12 across the depth), water's viscosity and no
// artificial viscosity (Monaghan's term, which the violent scenes use, shortens the period by
// 2 to 6 % here: docs/validation.md). One period of shaking at the first mode's frequency,
// 10 mm each way: the wave at the walls then reaches about 2 cm, two particle spacings. At
// this depth (h / L = 0.3, near the critical 0.337 of Tadjbakhsh & Keller 1960) the first
// nonlinear correction to the frequency is close to zero, so linear theory holds at that height.
std::string tank_scene(const std::string& method) {
    return R"({
  "solver": {"method": ")" +
           method + R"(", "particle_spacing": 0.01, "viscosity": 0.001},
  "container": {"min": [0, 0, 0], "max": [0.4, 0.3, 0.04],
                "motion": {"axis": [1, 0, 0], "amplitude": 0.01, "frequency": 1.2, "cycles": 1}},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.12, 0.04]}}]
})";
}

double linear_theory_period() {
    const double k = std::numbers::pi / kLength;
    return 2.0 * std::numbers::pi / std::sqrt(kGravity * k * std::tanh(k * kDepth));
}

double mean_x(const FluidState& f) {
    double s = 0.0;
    for (float x : f.x) s += x;
    return s / double(f.size());
}

// The free sloshing after the shaking, from t = 1 s (the shaking ends at 0.83 s) to 4 s.
testing::Oscillation free_sloshing(const std::string& method) {
    Simulation world = testing::world_from(tank_scene(method));
    testing::run_until(world, 1.0);
    std::vector<double> t, x;
    for (int i = 0; i <= 300; ++i) {
        testing::run_until(world, 1.0 + 0.01 * i);
        t.push_back(world.time());
        x.push_back(mean_x(world.fluid()));
    }
    const testing::Oscillation o = testing::measure_oscillation(t, x, 0.5 * kLength);
    const double expected = linear_theory_period();
    // scripts/plot_validation.sh plots these (docs/validation/sloshing.png).
    if (const char* dir = std::getenv("BUOY_VALIDATION_OUT")) {
        std::ofstream swing(std::string(dir) + "/sloshing_" + method + ".csv");
        swing << "t,x_c_minus_half_L\n";
        for (size_t i = 0; i < t.size(); ++i) swing << t[i] << "," << x[i] - 0.5 * kLength << "\n";
        std::ofstream cross(std::string(dir) + "/sloshing_" + method + "_crossings.csv");
        cross << "k,t,theory\n";
        for (size_t k = 0; k < o.crossings.size(); ++k)
            cross << k << "," << o.crossings[k] << ","
                  << o.crossings.front() + 0.5 * double(k) * expected << "\n";
    }
    std::printf(
        "sloshing (%s): first-mode period %.4f s over %d half periods (linear theory "
        "%.4f s, %+.2f %%), centre of mass swings up to %.2f mm\n",
        method.c_str(), o.period, o.half_periods, expected, 100.0 * (o.period / expected - 1.0),
        1e3 * o.amplitude);
    return o;
}

class Sloshing : public ::testing::TestWithParam<std::string> {};

TEST_P(Sloshing, FirstModePeriodWithinThreePercentOfLinearTheory) {
    const testing::Oscillation o = free_sloshing(GetParam());
    ASSERT_GE(o.half_periods, 5);  // the water still sloshes after three seconds
    const double expected = linear_theory_period();
    EXPECT_NEAR(o.period, expected, 0.03 * expected);
}

INSTANTIATE_TEST_SUITE_P(Methods, Sloshing, ::testing::Values("wcsph", "dfsph"));

}  // namespace
}  // namespace buoy
