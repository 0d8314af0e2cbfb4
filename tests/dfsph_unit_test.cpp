// DFSPH in a moving scene: every step's density solve ends within its tolerance, momentum
// passes to the bodies, and the scene keys are read and checked.
#include <gtest/gtest.h>

#include <string>

#include "buoy/scene.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

WorldDef dfsph_bodies() {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_bodies.json");
    def.solver.method = "dfsph";
    def.solver.time_step_max = 0.003f;
    return def;
}

TEST(Dfsph, EveryStepEndsWithinTheDensityTolerance) {
    Simulation world(dfsph_bodies(), testing::test_options());
    const DfsphDef& settings = world.def().solver.dfsph;
    for (int i = 0; i < 40; ++i) {
        world.step();
        const SolveStats& d = world.stats().last_density_solve;
        ASSERT_LE(d.mean_error, settings.density_tolerance) << "step " << i;
        ASSERT_LT(d.iterations, settings.max_iterations) << "step " << i;
        ASSERT_GE(d.iterations, settings.min_iterations) << "step " << i;
        const SolveStats& v = world.stats().last_divergence_solve;
        ASSERT_LE(v.mean_error, settings.divergence_tolerance) << "step " << i;
    }
    // Steps of the CFL bound without a speed of sound: many times WCSPH's here.
    EXPECT_GT(world.stats().dt_max, 0.002);
    // The falling ball reached the water and the fluid pushed it (pressure coupling).
    const glm::dvec3 f = world.bodies().fluid_force(0);
    EXPECT_GT(f.y, 0.0);
}

TEST(Dfsph, InteriorFactorIsTheLatticeFactorAndNoneExceedsTheCap) {
    // A still block, deep enough that its middle has a full neighbourhood: there the
    // gradients cancel and alpha = 1 / sum |m grad W|^2 over the lattice (lattice_alpha).
    WorldDef def = parse_scene(R"({"solver": {"method": "dfsph", "particle_spacing": 0.02},
        "container": {"min": [0, 0, 0], "max": [0.3, 0.3, 0.3]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.3, 0.3, 0.3]}}]})",
                               "interior.json");
    Simulation world(def, testing::test_options());
    world.refresh();
    const float expected = lattice_alpha(world.params());
    ASSERT_GT(expected, 0.0f);
    const FluidState& f = world.fluid();
    int interior = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const float alpha = world.dfsph().alpha[i];
        EXPECT_LE(alpha, world.dfsph().alpha_cap) << "particle " << i;
        const bool deep = f.x[i] > 0.1f && f.x[i] < 0.2f && f.y[i] > 0.1f && f.y[i] < 0.2f &&
                          f.z[i] > 0.1f && f.z[i] < 0.2f;
        if (!deep) continue;
        ++interior;
        EXPECT_NEAR(alpha, expected, 1e-4f * expected) << "particle " << i;
    }
    EXPECT_GT(interior, 50);
    EXPECT_FLOAT_EQ(world.dfsph().alpha_cap, kAlphaCapFactor * expected);
}

TEST(Dfsph, SceneKeysAreReadAndChecked) {
    const std::string base = R"({"solver": {"method": "dfsph", "dfsph": {%s}},
      "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}]})";
    auto scene = [&](const std::string& keys) {
        std::string json = base;
        json.replace(json.find("%s"), 2, keys);
        return json;
    };
    const WorldDef def = parse_scene(
        scene(R"("density_error": 0.001, "divergence_error": 0.002, "max_iterations": 50,
                 "min_iterations": 3, "warm_start": false, "boundary": "mirror")"),
        "t.json");
    EXPECT_FALSE(def.solver.dfsph.pressure_walls);
    EXPECT_TRUE(parse_scene(scene(""), "t.json").solver.dfsph.pressure_walls);  // the default
    EXPECT_TRUE(def.solver.is_dfsph());
    EXPECT_FLOAT_EQ(def.solver.dfsph.density_tolerance, 0.001f);
    EXPECT_FLOAT_EQ(def.solver.dfsph.divergence_tolerance, 0.002f);
    EXPECT_EQ(def.solver.dfsph.max_iterations, 50);
    EXPECT_EQ(def.solver.dfsph.min_iterations, 3);
    EXPECT_FALSE(def.solver.dfsph.warm_start);
    for (const auto& [keys, message] :
         {std::pair{R"("density_error": 0)", "solver.dfsph.density_error"},
          std::pair{R"("max_iterations": 0)", "solver.dfsph.max_iterations"},
          std::pair{R"("min_iterations": 200)", "solver.dfsph.min_iterations"},
          std::pair{R"("tolerance": 1)", "solver.dfsph.tolerance"},
          std::pair{R"("boundary": "akinci")", "solver.dfsph.boundary"}}) {
        try {
            parse_scene(scene(keys), "t.json");
            ADD_FAILURE() << keys << " was accepted";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
    try {
        parse_scene(R"({"solver": {"method": "pcisph"}, "container": {}})", "t.json");
        ADD_FAILURE() << "pcisph was accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("\"wcsph\" or \"dfsph\""), std::string::npos);
    }
}

}  // namespace
}  // namespace buoy
