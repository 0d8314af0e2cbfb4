// Morris & Monaghan 1997's switch for the artificial viscosity (sph/viscosity_switch.hpp): the
// law each particle's alpha follows, and what it does in a world: it stays near alpha_min in
// a still tank, rises where a dam break's front hits a wall, travels with its particle and
// is restored with the state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/viscosity_switch.hpp"
#include "validation_support.hpp"

namespace buoy {
namespace {

FluidParams switch_params() {
    FluidParams p;
    p.kernel = KernelConstants::for_support(0.04f);
    p.speed_of_sound = 20.0f;
    p.viscosity_switch = true;
    p.switch_alpha_min = 0.01f;
    p.switch_alpha_max = 0.5f;
    p.switch_decay = 0.2f;
    return p;
}

// d alpha/dt = -(alpha - alpha_min)/tau + s (alpha_max - alpha) with a steady compression s:
// alpha(t) = a_inf + (alpha_0 - a_inf) exp(-(1/tau + s) t), a_inf = (alpha_min/tau + s
// alpha_max) / (1/tau + s). Many small implicit steps follow it to first order in dt.
TEST(ViscositySwitch, AlphaFollowsTheLawOfMorrisAndMonaghan) {
    const FluidParams p = switch_params();
    const double inv_tau = p.switch_decay * p.speed_of_sound / (0.5 * p.kernel.h);  // 200 / s
    const float density = 1000.0f;
    for (double s : {0.0, 50.0, 1000.0}) {  // -div u [1/s]
        SCOPED_TRACE(s);
        const double rate = s * density;  // d rho / dt = -rho div u
        const double a_inf =
            (p.switch_alpha_min * inv_tau + s * p.switch_alpha_max) / (inv_tau + s);
        const double alpha0 = s == 0.0 ? 0.4 : 0.02;
        const double t_end = 2.0 / (inv_tau + s);  // two e-foldings
        const int steps = 4000;
        const float dt = float(t_end / steps);
        float alpha = float(alpha0);
        for (int i = 0; i < steps; ++i)
            alpha = advanced_switch_alpha(p, dt, float(rate), density, alpha);
        const double exact = a_inf + (alpha0 - a_inf) * std::exp(-(inv_tau + s) * t_end);
        EXPECT_NEAR(alpha, exact, 1e-3 * std::abs(alpha0 - a_inf));
    }
    // Expansion is no source: alpha decays as without one.
    EXPECT_EQ(advanced_switch_alpha(p, 1e-4f, -5e4f, density, 0.3f),
              advanced_switch_alpha(p, 1e-4f, 0.0f, density, 0.3f));
}

// Any step, however long, keeps alpha within [alpha_min, alpha_max]: a step far longer than
// tau lands on the steady state.
TEST(ViscositySwitch, AlphaStaysWithinItsBoundsForAnyStep) {
    const FluidParams p = switch_params();
    for (float dt : {1e-6f, 1e-3f, 1.0f, 1e6f})
        for (float rate : {-1e9f, 0.0f, 1e3f, 1e9f})
            for (float alpha : {p.switch_alpha_min, 0.2f, p.switch_alpha_max}) {
                const float next = advanced_switch_alpha(p, dt, rate, 1000.0f, alpha);
                EXPECT_GE(next, p.switch_alpha_min);
                EXPECT_LE(next, p.switch_alpha_max);
            }
    EXPECT_NEAR(advanced_switch_alpha(p, 1e6f, 1e9f, 1000.0f, 0.01f), p.switch_alpha_max, 1e-4);
    EXPECT_NEAR(advanced_switch_alpha(p, 1e6f, 0.0f, 1000.0f, 0.5f), p.switch_alpha_min, 1e-6);
}

// The switch as water impacts want it: a slow decay (l = 0.02), so that alpha builds up.
const char* kSwitch = R"("artificial_viscosity": {"model": "morris_monaghan1997",
                          "alpha_min": 0.0, "alpha_max": 0.2, "decay": 0.02})";
const ViscositySwitchDef kSwitchDef{0.0f, 0.2f, 0.02f};

float max_of(const ParticleFloats& a) {
    return *std::max_element(a.begin(), a.end());
}
double mean_of(const ParticleFloats& a) {
    return std::accumulate(a.begin(), a.end(), 0.0) / double(a.size());
}

// A still column (the hydrostatic test's tank, settled): nothing compresses it but its sound
// waves, and alpha stays a small part of alpha_max.
TEST(ViscositySwitch, StaysLowInAStillTank) {
    Simulation world = testing::world_from(std::string(R"({
  "solver": {"particle_spacing": 0.0125, "viscosity": 0.5, "speed_of_sound": 20, )") +
                                           kSwitch +
                                           R"(},
  "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}]})");
    testing::run_until(world, 0.5);
    world.refresh();
    const ParticleFloats& alpha = world.switch_alpha();
    ASSERT_EQ(alpha.size(), world.fluid().size());
    std::printf("still tank at 0.5 s: alpha mean %.2e, max %.2e (alpha_max 0.2)\n", mean_of(alpha),
                max_of(alpha));
    EXPECT_LT(mean_of(alpha), 0.01 * 0.2);
    EXPECT_LT(max_of(alpha), 0.05 * 0.2);
}

// A dam break (tests/scenes/small_dam.json, its nozzle and obstacle gone): while the column
// collapses alpha stays low; where its front hits the far wall it rises to a good part of
// alpha_max, there and not in the reservoir behind.
TEST(ViscositySwitch, RisesWhereTheFrontHitsTheWall) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
    def.emitters.clear();
    def.obstacles.clear();
    def.solver.viscosity_switch = kSwitchDef;
    Simulation world(def, testing::test_options());
    testing::run_until(world, 0.08);
    world.refresh();
    const double collapsing = mean_of(world.switch_alpha());
    float impact = 0.0f;
    double behind = 0.0;
    while (world.time() < 0.3) {
        world.step();
        world.refresh();
        const FluidState& f = world.fluid();
        const ParticleFloats& alpha = world.switch_alpha();
        double sum = 0.0;
        size_t count = 0;
        for (size_t i = 0; i < f.size(); ++i) {
            if (f.x[i] > 0.5f) impact = std::max(impact, alpha[i]);
            if (f.x[i] < 0.1f) sum += alpha[i], ++count;
        }
        if (count) behind = std::max(behind, sum / double(count));
    }
    std::printf(
        "dam break: alpha mean %.2e while collapsing (0.08 s); max %.3f at the far wall, "
        "mean behind at most %.2e (alpha_max 0.2)\n",
        collapsing, impact, behind);
    EXPECT_LT(collapsing, 0.02 * 0.2);
    EXPECT_GT(impact, 0.3f * 0.2f);
    EXPECT_LT(behind, 0.1 * 0.2);
}

// The alphas are state: a world restored from a saved state steps on bit for bit as the one
// that saved it.
TEST(ViscositySwitch, AlphasAreRestoredWithTheState) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
    def.solver.viscosity_switch = kSwitchDef;
    Simulation world(def, testing::test_options());
    testing::run_until(world, 0.2);
    world.refresh();
    ASSERT_GT(max_of(world.switch_alpha()), 0.0f);
    const std::string saved = world.save_state();
    Simulation restored(def, testing::test_options());
    restored.restore_state(saved);
    EXPECT_EQ(restored.switch_alpha(), world.switch_alpha());
    for (int i = 0; i < 50; ++i) world.step(), restored.step();
    world.refresh(), restored.refresh();
    EXPECT_EQ(restored.fluid().x, world.fluid().x);
    EXPECT_EQ(restored.fluid().vy, world.fluid().vy);
    EXPECT_EQ(restored.switch_alpha(), world.switch_alpha());
    EXPECT_EQ(world.switch_alpha().size(), world.fluid().size());  // the nozzle's new particles
}

}  // namespace
}  // namespace buoy
