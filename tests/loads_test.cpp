// The fluid's load on the container (output.loads, RunStatistics::container_impulse): what the
// walls and obstacles carry, from the fluid's momentum balance over each step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

void run_until(Simulation& world, double t) {
    while (world.time() < t - 1e-12) world.step(t - world.time());
}

// A still tank's floor carries the water's weight, M g, and the side walls nothing. 8 x 8 x 4
// particles, averaged over 1 s after 1 s of settling: the load differs from M g by the change
// of the fluid's momentum over that second, M (v(2) - v(1)), a few mm/s of the column's last
// bobbing against g's 9.81 m/s; 0.5 % is asserted.
TEST(Loads, AStillTanksFloorCarriesTheWatersWeight) {
    for (const char* method : {"wcsph", "dfsph"}) {
        Simulation w(parse_scene(std::string(R"({
          "solver": {"method": ")") + method +
                                     R"(", "particle_spacing": 0.025,
                     "viscosity": 0.5, "speed_of_sound": 20},
          "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
          "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}]
        })",
                                 "loads-test"),
                     testing::test_options());
        ASSERT_EQ(w.fluid().size(), 256u);
        run_until(w, 1.0);
        const glm::dvec3 before = w.stats().container_impulse;
        run_until(w, 2.0);
        const glm::dvec3 load = (w.stats().container_impulse - before) / 1.0;
        const double weight = double(w.fluid().mass) * 256.0 * 9.81;
        std::printf(
            "%s: load on the still tank (%.4f, %.4f, %.4f) N, the water weighs %.4f N "
            "(%+.3f %%)\n",
            method, load.x, load.y, load.z, weight, 100.0 * (-load.y / weight - 1.0));
        EXPECT_NEAR(load.y, -weight, 0.005 * weight) << method;
        EXPECT_NEAR(load.x, 0.0, 0.005 * weight) << method;
        EXPECT_NEAR(load.z, 0.0, 0.005 * weight) << method;
    }
}

// With output.loads false nothing is summed (buoy bench's setting).
TEST(Loads, OffWhenTheSceneSaysSo) {
    Simulation w(parse_scene(R"({
      "solver": {"particle_spacing": 0.025},
      "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}],
      "output": {"loads": false}
    })",
                             "loads-test"),
                 testing::test_options());
    run_until(w, 0.01);
    EXPECT_EQ(w.stats().container_impulse, glm::dvec3(0.0));
}

}  // namespace
}  // namespace buoy
