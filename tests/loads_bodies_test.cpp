// The container's load with bodies in the water (output.loads): floating bodies add their
// weight to what the floor carries, through the water, with either coupling and either
// method. The bodies' share is taken out of the fluid's momentum balance in two different ways
// (pressure coupling: the reaction of the force on them; impulse coupling: their contacts act
// outside the balance), so this checks both (Simulation::add_container_impulse).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "scene/scene_loader.hpp"
#include "test_options.hpp"
#include "validation_support.hpp"

namespace buoy {
namespace {

// tests/scenes/small_bodies.json: a ball and a box (5.86 N together) dropped into 176.6 N of
// water. By 1 s they float; the load is averaged over 1 to 1.5 s. The average differs from the
// weight by the change of the water's and the bodies' vertical momentum over the window
// divided by its length (the load's momentum balance holds to 1e-4 N), so this also catches
// water that does not come to rest: with one density correction a step, DFSPH's water rang
// vertically at about 125 Hz, undamped (rms momentum 0.15 kg m/s), and this read -0.26 ...
// +0.51 % on the AVX2, SSE4 and scalar paths (docs/validation.md). 0.5 %.
void expect_floor_carries_water_and_bodies(const std::string& method, const std::string& coupling) {
    WorldDef def = load_scene(std::string(BUOY_SOURCE_DIR) + "/tests/scenes/small_bodies.json");
    def.solver.method = method;
    def.coupling.method =
        coupling == "impulse" ? CouplingMethod::Impulse : CouplingMethod::Pressure;
    Simulation w(def, testing::test_options());
    testing::run_until(w, 1.0);
    const glm::dvec3 before = w.stats().container_impulse;
    testing::run_until(w, 1.5);
    const glm::dvec3 load = (w.stats().container_impulse - before) / 0.5;
    double weight = double(w.fluid().mass) * double(w.fluid().size()) * 9.81;
    for (size_t k = 0; k < w.bodies().size(); ++k) weight += double(w.bodies().mass(k)) * 9.81;
    std::printf(
        "%s, %s coupling: the floor carries %.3f N; water and bodies weigh %.3f N "
        "(%+.3f %%)\n",
        method.c_str(), coupling.c_str(), -load.y, weight, 100.0 * (-load.y / weight - 1.0));
    EXPECT_NEAR(-load.y, weight, 0.005 * weight);
    EXPECT_NEAR(load.x, 0.0, 0.005 * weight);
    EXPECT_NEAR(load.z, 0.0, 0.005 * weight);
}

TEST(Loads, FloatingBodiesAddTheirWeightWcsphPressureCoupling) {
    expect_floor_carries_water_and_bodies("wcsph", "pressure");
}
TEST(Loads, FloatingBodiesAddTheirWeightWcsphImpulseCoupling) {
    expect_floor_carries_water_and_bodies("wcsph", "impulse");
}
TEST(Loads, FloatingBodiesAddTheirWeightDfsphPressureCoupling) {
    expect_floor_carries_water_and_bodies("dfsph", "pressure");
}

}  // namespace
}  // namespace buoy
