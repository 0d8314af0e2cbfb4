// Simulation behaviour: emitters, particles leaving the domain, obstacles, wall slip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "buoy/scene.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/time_step.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

Simulation world_from(const std::string& json) {
    return Simulation(parse_scene(json, "world-test"), testing::test_options());
}

void run_until(Simulation& world, double t) {
    while (world.time() < t - 1e-12) world.step(t - world.time());
}

// A nozzle of radius 0.03 at spacing 0.02 is a disc of 9 lattice points; at 1 m/s it releases
// a layer every 0.02 s, and stops exactly at its budget.
TEST(Emitter, PoursAtItsRateAndStopsAtTheBudget) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 20, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.6, 0.4]},
      "emitters": [{"position": [0.2, 0.5, 0.2], "direction": [0, -1, 0], "radius": 0.03,
                    "speed": 1.0, "max_particles": 100}]})");
    EXPECT_EQ(w.fluid().size(), 0u);
    run_until(w, 0.101);
    // 5 layers of 9 due by t = 0.1 s (one more may be released within the last step).
    EXPECT_GE(w.fluid().size(), 45u);
    EXPECT_LE(w.fluid().size(), 54u);
    for (size_t i = 0; i < w.fluid().size(); ++i) {
        EXPECT_NEAR(w.fluid().vy[i], -1.0f, 0.2f);  // released at the nozzle speed
        EXPECT_LT(std::hypot(w.fluid().x[i] - 0.2f, w.fluid().z[i] - 0.2f), 0.031f);
    }
    run_until(w, 0.5);
    EXPECT_EQ(w.fluid().size(), 100u);
    EXPECT_EQ(w.emitted_particles(), 100);
}

TEST(Emitter, AGivenRateSpacesTheLayers) {
    // Full rate: 9 particles per 0.02 s = 450/s. Asked for 150/s: a layer every 0.06 s.
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 20, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.6, 0.4]},
      "emitters": [{"position": [0.2, 0.5, 0.2], "radius": 0.03, "speed": 1.0, "rate": 150,
                    "max_particles": 1000}]})");
    run_until(w, 0.301);
    EXPECT_GE(w.fluid().size(), 45u);  // 5 layers in 0.3 s
    EXPECT_LE(w.fluid().size(), 54u);
    try {
        Simulation too_fast = world_from(R"({
          "container": {"min": [0, 0, 0], "max": [0.4, 0.6, 0.4]},
          "emitters": [{"position": [0.2, 0.5, 0.2], "radius": 0.03, "speed": 1.0, "rate": 5000}]})");
        FAIL() << "accepted a rate above the nozzle's";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "world-test: emitters[0].rate: 5000 particles/s is more than"),
                  std::string::npos)
            << e.what();
    }
}

// The viewer's "pour": the scene's emitter starts now (not at its own later start) and pours
// the extra particles too; two pours are one stream, so no particle lands on top of another.
TEST(Emitter, PouringExtendsTheFirstEmitterAndNeverStacksParticles) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 20, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.6, 0.4]},
      "emitters": [{"position": [0.2, 0.5, 0.2], "radius": 0.03, "speed": 1.0, "start": 5.0,
                    "max_particles": 90}]})");
    EmitterDef unused;
    w.pour(unused, 27);
    w.pour(unused, 27);
    run_until(w, 0.5);
    // The scene's emitter starts now, with its own 90 and the 54 poured (9 a layer), in one
    // stream.
    EXPECT_EQ(w.fluid().size(), 144u);
    const FluidState& f = w.fluid();
    for (size_t i = 0; i < f.size(); ++i)
        for (size_t j = i + 1; j < f.size(); ++j) {
            const float dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j], dz = f.z[i] - f.z[j];
            ASSERT_GT(dx * dx + dy * dy + dz * dz, 0.25f * 0.02f * 0.02f) << i << " and " << j;
        }
    // With no emitter in the scene, the nozzle given is used.
    Simulation empty = world_from(R"({"solver": {"particle_spacing": 0.02, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.6, 0.4]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.04]}}]})");
    const size_t block = empty.fluid().size();
    EmitterDef nozzle;
    nozzle.position = {0.2f, 0.5f, 0.2f};
    nozzle.radius = 0.03f;
    empty.pour(nozzle, 18);
    run_until(empty, 0.5);
    EXPECT_EQ(empty.fluid().size(), block + 18u);
}

// Fluid thrown out of an open tank, far above its walls, leaves the domain: it is removed and
// counted, never indexed out of bounds.
TEST(Domain, ParticlesLeavingAnOpenTopAreRemovedAndCounted) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 20, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.3, 0.3, 0.3], "open_top": true},
      "fluid": [{"box": {"min": [0.1, 0.2, 0.1], "max": [0.2, 0.26, 0.2]}, "velocity": [0, 6, 0]}]})");
    const size_t n = w.fluid().size();
    ASSERT_EQ(n, 5u * 3u * 5u);
    run_until(w, 0.2);  // 1.2 m up: beyond the domain (one tank height above the top)
    w.refresh();
    EXPECT_EQ(w.fluid().size(), 0u);
    EXPECT_EQ(w.stats().particles_lost, long(n));
}

TEST(Obstacle, NoFluidIsCreatedInsideOrEntersIt) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 30, "artificial_viscosity": 0.05},
      "container": {"min": [0, 0, 0], "max": [0.6, 0.5, 0.2]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.3, 0.3, 0.2]}}],
      "obstacles": [{"box": {"min": [0.2, 0, 0.06], "max": [0.4, 0.1, 0.14]}}]})");
    const Aabb box{{0.2f, 0.0f, 0.06f}, {0.4f, 0.1f, 0.14f}};
    auto inside = [&](const FluidState& f) {
        long n = 0;
        for (size_t i = 0; i < f.size(); ++i) n += box.contains({f.x[i], f.y[i], f.z[i]}) ? 1 : 0;
        return n;
    };
    // The block overlaps the obstacle: those lattice points (and a half-spacing rim) are skipped.
    EXPECT_EQ(inside(w.fluid()), 0);
    EXPECT_LT(w.fluid().size(), 15u * 15u * 10u);
    for (int k = 1; k <= 4; ++k) {
        run_until(w, 0.1 * k);
        EXPECT_EQ(inside(w.fluid()), 0) << "t = " << w.time();
    }
}

// A thin sheet sliding along the floor: the no-slip floor brakes it, the free-slip one does not.
double mean_speed_after_sliding(const std::string& slip) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.01, "speed_of_sound": 20, "viscosity": 0.2},
      "container": {"min": [0, 0, 0], "max": [0.6, 0.2, 0.1], "slip": ")" +
                              slip + R"("},
      "fluid": [{"box": {"min": [0.1, 0, 0], "max": [0.3, 0.03, 0.1]}, "velocity": [1, 0, 0]}]})");
    run_until(w, 0.05);
    double sum = 0;
    for (float v : w.fluid().vx) sum += v;
    return sum / double(w.fluid().size());
}

// Reference: Stokes' first problem. A fluid at U over a wall that holds it still loses
// 2 mu U sqrt(t / (pi nu)) of momentum per unit area by time t: 11.9 % of this sheet's.
TEST(Walls, NoSlipBrakesASlidingSheetLikeAStokesLayerAndFreeSlipDoesNot) {
    const double mu = 0.2, rho0 = 1000.0, depth = 0.03, t = 0.05, u = 1.0;
    const double stokes_loss =
        2.0 * mu * u * std::sqrt(t / (M_PI * mu / rho0)) / (rho0 * depth * u);
    const double free_slip = mean_speed_after_sliding("free");
    const double no_slip = mean_speed_after_sliding("no-slip");
    const double loss = 1.0 - no_slip / u;
    std::printf(
        "after 0.05 s: free-slip %.4f m/s, no-slip %.4f m/s: momentum loss %.1f %% "
        "(Stokes layer %.1f %%, ratio %.2f)\n",
        free_slip, no_slip, 100 * loss, 100 * stokes_loss, loss / stokes_loss);
    EXPECT_GT(free_slip, 0.99);  // free-slip walls exert no friction
    // One layer of wall viscosity under-resolves the 3 mm Stokes layer (measured 45 % of the
    // exact loss at this resolution): asserted within a factor of 3 either way.
    EXPECT_GT(loss, stokes_loss / 3.0);
    EXPECT_LT(loss, stokes_loss * 3.0);
}

}  // namespace
}  // namespace buoy

namespace buoy {
namespace {

// The warning `buoy run` and the viewer print for a scene whose constants force steps under a
// microsecond: it names the key, its value, the step and the rule; an ordinary scene has none.
TEST(TimeStep, ConstantsThatForceTinyStepsAreNamedInAWarning) {
    const char* text = R"({"solver": {"particle_spacing": 0.02, "speed_of_sound": SOUND},
        "container": {"min": [0,0,0], "max": [0.4,0.4,0.2]},
        "fluid": [{"box": {"min": [0,0,0], "max": [0.2,0.2,0.2]}}]})";
    auto warning_for = [&](const std::string& sound) {
        std::string scene = text;
        scene.replace(scene.find("SOUND"), 5, sound);
        const WorldDef def = parse_scene(scene, "tiny.json");
        const Simulation world(def, testing::test_options());
        return tiny_time_step_warning(def.solver, world.params());
    };
    EXPECT_EQ(warning_for("30"), "");
    // cfl s / c = 0.4 x 0.02 / 4.3e9 = 1.86e-12 s.
    EXPECT_EQ(warning_for("4.3e9"),
              "solver.speed_of_sound = 4.3e+09 limits the time step to 1.86e-12 s (cfl s / c): "
              "each simulated second takes 5.37e+11 steps");
}

}  // namespace
}  // namespace buoy
