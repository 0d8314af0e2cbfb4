// Divergence-free SPH (Bender & Koschier 2015, 2017): a still tank at steps 20 times WCSPH's,
// with the density held at rest within the solver's tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "test_options.hpp"
#include "validation_support.hpp"

namespace buoy {
namespace {

// The WCSPH hydrostatic tank (tests/hydrostatic_test.cpp) with DFSPH: 16 x 16 x 8 particles,
// H = 0.2 m, steps up to 5 ms (WCSPH's CFL step there is 0.25 ms). Probes: the height, the
// pressure 6.25 mm above the floor at the centre and at x = 0.05 and 0.15 m, at mid-depth,
// and (floor_probes) on a 7 x 3 grid over the floor at the same height.
constexpr int kFloorProbes = 21;

std::string tank_json() {
    std::string probes = R"({"name": "H", "type": "height", "position": [0.1, 0.05]},
             {"name": "P_bottom", "type": "pressure", "position": [0.1, 0.00625, 0.05]},
             {"name": "P_mid", "type": "pressure", "position": [0.1, 0.1, 0.05]},
             {"name": "P_bottom_left", "type": "pressure", "position": [0.05, 0.00625, 0.05]},
             {"name": "P_bottom_right", "type": "pressure", "position": [0.15, 0.00625, 0.05]})";
    for (int p = 0; p < kFloorProbes; ++p) {
        const double x = 0.025 * (1 + p / 3), z = 0.025 * (1 + p % 3);
        probes += ",\n             {\"name\": \"P_floor_" + std::to_string(p) +
                  "\", \"type\": \"pressure\", \"position\": [" + std::to_string(x) +
                  ", 0.00625, " + std::to_string(z) + "]}";
    }
    return R"({
  "solver": {"method": "dfsph", "particle_spacing": 0.0125, "viscosity": 0.5,
             "time_step": {"max": 0.005}},
  "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}],
  "probes": [)" +
           probes + "]\n}";
}

// The largest (rho - rho0) / rho0 and the largest speed over the particles.
std::pair<double, double> densest_and_fastest(const FluidState& f, double rho0) {
    double worst = 0, fastest = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        worst = std::max(worst, (f.density[i] - rho0) / rho0);
        fastest = std::max(
            fastest, double(std::sqrt(f.vx[i] * f.vx[i] + f.vy[i] * f.vy[i] + f.vz[i] * f.vz[i])));
    }
    return {worst, fastest};
}

struct Settled {
    double height = 0, p_bottom = 0, p_mid = 0;
    double p_three = 0;  // mean of the three bottom probes (x = 0.05, 0.1, 0.15 m)
    // Mean of the 21 probes over the floor: the bottom pressure. One probe sits in the first
    // layer of particles, and where they settled moves it by up to 5 % either way (measured:
    // -4.3 ... +5.8 % across the 21 and the SIMD paths), which the floor's mean averages out;
    // the three probes still move by -0.6 ... +1.6 % with the rounding of the path.
    double p_floor = 0;
};

// Settles for 1.5 s, then averages the probes over 0.5 s (every 0.025 s).
Settled settle(Simulation& world) {
    testing::run_until(world, 1.5);
    Settled s;
    int samples = 0;
    for (double t = 1.525; t <= 2.0 + 1e-9; t += 0.025, ++samples) {
        testing::run_until(world, t);
        const auto v = world.probe_values();
        s.height += v[0], s.p_bottom += v[1], s.p_mid += v[2];
        s.p_three += (v[1] + v[3] + v[4]) / 3.0;
        double floor = 0.0;
        for (int p = 0; p < kFloorProbes; ++p) floor += v[size_t(5 + p)];
        s.p_floor += floor / kFloorProbes;
    }
    s.height /= samples, s.p_bottom /= samples, s.p_mid /= samples;
    s.p_three /= samples, s.p_floor /= samples;
    return s;
}

TEST(Dfsph, StillTankHoldsRestDensityWithLargeSteps) {
    Simulation world = testing::world_from(tank_json());
    const size_t particles = world.fluid().size();
    ASSERT_EQ(particles, 16u * 16u * 8u);
    const Settled s = settle(world);
    const double rho0 = 1000.0, g = 9.81;
    const double expect_mid = rho0 * g * (s.height - 0.1);
    const RunStatistics& st = world.stats();
    world.refresh();
    const FluidState& f = world.fluid();
    const auto [worst, max_speed] = densest_and_fastest(f, rho0);
    const double mean_dt = st.steps > 0 ? world.time() / double(st.steps) : 0.0;
    std::printf(
        "dfsph tank: H = %.4f m, p_mid = %.1f Pa (rho0 g (H - y) = %.1f, %+.2f %%), p_bottom = "
        "%.1f Pa, over three probes %.1f Pa, over the floor %.1f Pa (%.1f), max density error "
        "%.3f %%, max speed %.4f m/s, mean dt %.2f ms, iterations per step %.1f (density) %.1f "
        "(divergence), worst solve %.4f %%\n",
        s.height, s.p_mid, expect_mid, 100 * (s.p_mid / expect_mid - 1), s.p_bottom, s.p_three,
        s.p_floor, rho0 * g * (s.height - 0.00625), 100 * worst, max_speed, 1e3 * mean_dt,
        double(st.density_iterations) / double(st.steps),
        double(st.divergence_iterations) / double(st.steps), 100 * st.max_solver_density_error);

    // Every density solve stopped at its tolerance (0.05 % mean), none at the iteration cap.
    EXPECT_LE(st.max_solver_density_error, 0.0005);
    EXPECT_NEAR(s.height, 0.2, 0.2 * 0.05);               // the column keeps its height
    EXPECT_NEAR(s.p_mid, expect_mid, 0.03 * expect_mid);  // as the WCSPH test
    EXPECT_GT(mean_dt, 0.002);  // at least 8 times WCSPH's 0.25 ms in this tank
    EXPECT_EQ(f.size(), particles);
    EXPECT_EQ(st.particles_lost, 0);
    // The walls' own pressure holds the column (38 % too much in the first layer without);
    // within 1 % at the tighter tolerance of the test below.
    const double expect_bottom = rho0 * g * (s.height - 0.00625);
    EXPECT_NEAR(s.p_floor, expect_bottom, 0.03 * expect_bottom);
    EXPECT_LT(max_speed, 0.05);
    (void)worst;  // asserted at the tighter tolerance below
}

// The issue's bounds on the first layer's pressure, the densest particle and settling, with
// the walls solving for their own pressure (the default "boundary": "pressure"; mirroring
// kappa_i instead put the first layer's pressure 38 % above rho0 g (H - y), docs/validation.md)
// and the density solve run to a mean error of 0.01 %. At the default 0.05 % the densest
// particle is 0.35 ... 0.47 % above rest (the solve bounds the mean, not the largest), and
// the bottom pressure lands anywhere within -1 ... +1.5 % of rho0 g (H - y) depending on
// the rounding of the SIMD path (the settled arrangement differs).
TEST(Dfsph, StillTankAtTightToleranceHoldsBottomPressureAndPeakDensity) {
    std::string json = tank_json();
    const std::string step = R"("time_step": {"max": 0.005}})";
    const size_t at = json.find(step);
    ASSERT_NE(at, std::string::npos);
    json.replace(at, step.size(),
                 R"("time_step": {"max": 0.005},
             "dfsph": {"density_error": 0.0001, "max_iterations": 300}})");
    Simulation world = testing::world_from(json);
    ASSERT_TRUE(world.def().solver.dfsph.pressure_walls);
    const Settled s = settle(world);
    const double rho0 = 1000.0, g = 9.81;
    const double expect_bottom = rho0 * g * (s.height - 0.00625);
    const RunStatistics& st = world.stats();
    world.refresh();
    const auto [worst, max_speed] = densest_and_fastest(world.fluid(), rho0);
    std::printf(
        "dfsph tank, 0.01 %% tolerance: 6.25 mm above the floor p = %.1f Pa at the centre, "
        "%.1f Pa over three probes, %.1f Pa over the floor (rho0 g (H - y) = %.1f: %+.2f %%, "
        "%+.2f %%, %+.2f %%), max density error %.3f %%, max speed %.4f m/s, iterations per "
        "step %.1f, worst solve %.4f %%\n",
        s.p_bottom, s.p_three, s.p_floor, expect_bottom, 100 * (s.p_bottom / expect_bottom - 1),
        100 * (s.p_three / expect_bottom - 1), 100 * (s.p_floor / expect_bottom - 1), 100 * worst,
        max_speed, double(st.density_iterations) / double(st.steps),
        100 * st.max_solver_density_error);
    EXPECT_LE(st.max_solver_density_error, 0.0001);
    EXPECT_NEAR(s.p_floor, expect_bottom, 0.01 * expect_bottom);
    EXPECT_LT(worst, 0.001);
    EXPECT_LT(max_speed, 0.05);
}

// Still water must stay still, not ring. tests/scenes/small_bodies.json's tank without its
// bodies (0.4 x 0.15 x 0.3 m of water, spacing 25 mm, DFSPH's own steps of about 1 ms): after
// 2 s, the r.m.s. of the water's mean vertical velocity over the next 300 steps. With one
// density correction a step the warm-started solve kept a vertical mode ringing at about an
// eighth of the step rate, undamped: 7.58 mm/s (measured 2026-12-21, AVX2); with two
// corrections (Bender & Koschier's loop, the default) 0.95 ... 1.39 mm/s on the AVX2, SSE4 and
// both scalar paths. Bound 3 mm/s.
TEST(Dfsph, StillWaterDoesNotRing) {
    WorldDef def = load_scene(std::string(BUOY_SOURCE_DIR) + "/tests/scenes/small_bodies.json");
    def.solver.method = "dfsph";
    def.bodies.clear();
    Simulation w(def, testing::test_options());
    testing::run_until(w, 2.0);
    double sum_v2 = 0.0;
    const int steps = 300;
    for (int k = 0; k < steps; ++k) {
        w.step(1e9);
        double vy = 0.0;
        for (float v : w.fluid().vy) vy += double(v);
        vy /= double(w.fluid().size());
        sum_v2 += vy * vy;
    }
    const double rms = std::sqrt(sum_v2 / steps);
    std::printf(
        "dfsph still water: r.m.s. mean vertical velocity %.2f mm/s over %d steps to t = %.3f s\n",
        1000.0 * rms, steps, w.time());
    EXPECT_LT(rms, 0.003);
}

}  // namespace
}  // namespace buoy
