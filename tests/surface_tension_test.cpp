// Surface tension: a weightless cube of fluid rounds off.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "validation_support.hpp"

namespace buoy {
namespace {

// Surface tension (Müller et al. 2003, eq. 19) pulls a weightless cube of fluid towards a
// sphere: its corners, at sqrt(3) L / 2 from the centre, retract. Without tension it stays a
// cube.
double corner_distance_after(double sigma, double t) {
    Simulation w = testing::world_from(R"({
      "solver": {"particle_spacing": 0.004, "speed_of_sound": 10, "viscosity": 0.05,
                 "gravity": [0, 0, 0], "surface_tension": )" +
                                       std::to_string(sigma) + R"(},
      "container": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
      "fluid": [{"box": {"min": [0.03, 0.03, 0.03], "max": [0.07, 0.07, 0.07]}}]})");
    // The particles of the cube's 8 corner regions (initially beyond 0.8 of the corner
    // distance), tracked by id; their mean distance from the centroid after t.
    auto distance = [](const FluidState& f, size_t i, const std::array<double, 3>& c) {
        return std::sqrt((f.x[i] - c[0]) * (f.x[i] - c[0]) + (f.y[i] - c[1]) * (f.y[i] - c[1]) +
                         (f.z[i] - c[2]) * (f.z[i] - c[2]));
    };
    std::set<uint32_t> corner;
    {
        const FluidState& f = w.fluid();
        const auto c = testing::centroid(f);
        double far = 0;
        for (size_t i = 0; i < f.size(); ++i) far = std::max(far, distance(f, i, c));
        for (size_t i = 0; i < f.size(); ++i)
            if (distance(f, i, c) > 0.8 * far) corner.insert(f.id[i]);
    }
    testing::run_until(w, t);
    const FluidState& f = w.fluid();
    const auto c = testing::centroid(f);
    double sum = 0;
    for (size_t i = 0; i < f.size(); ++i)
        if (corner.count(f.id[i])) sum += distance(f, i, c);
    return sum / double(corner.size());
}

TEST(SurfaceTension, RoundsAWeightlessCube) {
    const double start = corner_distance_after(0.0, 0.0);
    const double without = corner_distance_after(0.0, 0.1);
    const double with = corner_distance_after(0.1, 0.1);
    std::printf(
        "corner particles' distance from the centre: start %.4f m; after 0.1 s "
        "without tension %.4f m, with sigma = 0.1 N/m %.4f m\n",
        start, without, with);
    EXPECT_NEAR(without, start, 0.02 * start);  // no tension: the cube keeps its corners
    EXPECT_LT(with, 0.95 * start);              // tension: they retract by more than 5 %
}

}  // namespace
}  // namespace buoy
