// Hydrostatic tank: a still column settles to p = rho0 g (H - y) with under 1 % compression,
// and keeps every particle and its mass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "validation_support.hpp"

namespace buoy {
namespace {

// 16 x 16 x 8 particles, H = 0.2 m. c = 20 m/s gives an expected compression at the bottom
// of g H / c^2 = 0.5 %. The viscosity is raised to damp the sloshing sound waves, so the
// column settles within the run.
// (SOLVER_EXTRA is replaced by further solver keys.)
const char* kTank = R"({
  "solver": {"particle_spacing": 0.0125, "viscosity": 0.5, "speed_of_sound": 20SOLVER_EXTRA},
  "container": {"min": [0, 0, 0], "max": [0.2, 0.4, 0.1]},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.1]}}],
  "probes": [{"name": "H", "type": "height", "position": [0.1, 0.05]},
             {"name": "P_bottom", "type": "pressure", "position": [0.1, 0.00625, 0.05]},
             {"name": "P_mid", "type": "pressure", "position": [0.1, 0.1, 0.05]},
             {"name": "S_deep", "type": "pressure", "position": [0.0, 0.1, 0.05],
              "diameter": 0.05, "normal": [1, 0, 0]},
             {"name": "S_surface", "type": "pressure", "position": [0.0, 0.19, 0.05],
              "diameter": 0.08, "normal": [1, 0, 0]},
             {"name": "P_surface", "type": "pressure", "position": [0.0, 0.19, 0.05]}]
})";

// The hydrostatic pressure rho0 g (H - y) averaged over a vertical round face of radius R
// centred at height yc (dry above H): a midpoint sum over thin horizontal strips.
double face_mean_hydrostatic(double rho0, double g, double h, double yc, double radius) {
    const int strips = 20000;
    double sum = 0.0, area = 0.0;
    for (int k = 0; k < strips; ++k) {
        const double y = -radius + (k + 0.5) * 2.0 * radius / strips;
        const double width = 2.0 * std::sqrt(radius * radius - y * y);
        sum += width * rho0 * g * std::max(0.0, h - (yc + y));
        area += width;
    }
    return sum / area;
}

// The tank with `solver_extra` (", key: value" pairs) added to its solver.
std::string tank_with(const std::string& solver_extra) {
    std::string scene = kTank;
    scene.replace(scene.find("SOLVER_EXTRA"), 12, solver_extra);
    return scene;
}

// Asserts the settled tank's figures; the sensor face across the surface (whose reading depends
// on how the top layer's pressure is held, below) within 15 % only with `check_surface_face`.
// Returns that face's relative error.
double expect_settled_hydrostatic(const std::string& scene, bool check_surface_face = true) {
    Simulation world = testing::world_from(scene);
    const size_t particles = world.fluid().size();
    EXPECT_EQ(particles, 16u * 16u * 8u);
    if (particles != 16u * 16u * 8u) return 0.0;
    const double g = 9.81, rho0 = 1000.0, y_bottom = 0.00625, y_mid = 0.1;

    // Settle for 1.5 s, then average the probes over 0.5 s (every 0.025 s).
    testing::run_until(world, 1.5);
    double h_sum = 0, pb_sum = 0, pm_sum = 0, sd_sum = 0, ss_sum = 0, ps_sum = 0;
    int samples = 0;
    for (double t = 1.525; t <= 2.0 + 1e-9; t += 0.025, ++samples) {
        testing::run_until(world, t);
        const auto v = world.probe_values();
        h_sum += v[0], pb_sum += v[1], pm_sum += v[2], sd_sum += v[3], ss_sum += v[4];
        ps_sum += v[5];
    }
    const double h = h_sum / samples, p_bottom = pb_sum / samples, p_mid = pm_sum / samples;
    const double expect_bottom = rho0 * g * (h - y_bottom), expect_mid = rho0 * g * (h - y_mid);
    std::printf(
        "hydrostatic: H = %.4f m, p_bottom = %.1f Pa (rho0 g (H - y) = %.1f, %+.2f %%), "
        "p_mid = %.1f Pa (%.1f, %+.2f %%)\n",
        h, p_bottom, expect_bottom, 100 * (p_bottom / expect_bottom - 1), p_mid, expect_mid,
        100 * (p_mid / expect_mid - 1));
    EXPECT_NEAR(h, 0.2, 0.2 * 0.02);  // the column keeps its height within 2 %
    // The probe sits in the first particle layer, whose packing after settling depends on the
    // float order of the sums: -1.73 % on AVX-512 and +1.36 % on the scalar path at 315c1a7,
    // and -3.0 ... +0.6 % (mean -0.9 %) for nine probes across the floor (docs/validation.md).
    // A change that only reorders sums can move this figure by that much.
    EXPECT_NEAR(p_bottom, expect_bottom, 0.02 * expect_bottom);
    EXPECT_NEAR(p_mid, expect_mid, 0.03 * expect_mid);

    // Sensor faces on the wall x = 0: one 5 cm across at mid-depth reads the pressure at its
    // centre (the field is linear); one 8 cm across, centred 8 mm below the surface, reads the
    // mean over its wet part (1.6 times the pressure at its centre, which a point probe
    // reads).
    const double s_deep = sd_sum / samples, s_surface = ss_sum / samples,
                 p_surface = ps_sum / samples;
    const double expect_deep = face_mean_hydrostatic(rho0, g, h, 0.1, 0.025);
    const double expect_surface = face_mean_hydrostatic(rho0, g, h, 0.19, 0.04);
    std::printf(
        "hydrostatic: sensor faces: deep %.1f Pa (%.1f, %+.2f %%), across the surface %.1f Pa "
        "(%.1f, %+.2f %%; a point probe at its centre %.1f Pa)\n",
        s_deep, expect_deep, 100 * (s_deep / expect_deep - 1), s_surface, expect_surface,
        100 * (s_surface / expect_surface - 1), p_surface);
    EXPECT_NEAR(s_deep, expect_deep, 0.03 * expect_deep);
    if (check_surface_face) {
        EXPECT_NEAR(s_surface, expect_surface, 0.15 * expect_surface);
    }

    // Density: at most 1 % above rest anywhere; below the surface layer (deeper than one
    // support radius) also at most 1 % below rest.
    world.refresh();
    const FluidState& f = world.fluid();
    const float support = world.params().kernel.h;
    double worst_compression = 0, worst_interior = 0, max_speed = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const double e = (f.density[i] - rho0) / rho0;
        worst_compression = std::max(worst_compression, e);
        if (f.y[i] < h - support) worst_interior = std::max(worst_interior, std::abs(e));
        max_speed =
            std::max(max_speed,
                     double(std::sqrt(f.vx[i] * f.vx[i] + f.vy[i] * f.vy[i] + f.vz[i] * f.vz[i])));
    }
    std::printf(
        "hydrostatic: max compression %.3f %%, max interior |error| %.3f %%, max speed %.4f m/s\n",
        100 * worst_compression, 100 * worst_interior, max_speed);
    EXPECT_LT(worst_compression, 0.01);
    EXPECT_LT(worst_interior, 0.01);
    EXPECT_LT(max_speed, 0.05);  // settled: far below sqrt(g H) = 1.4 m/s

    // Conservation: no particle lost or gained, so the mass is unchanged.
    EXPECT_EQ(f.size(), particles);
    EXPECT_EQ(world.stats().particles_lost, 0);
    EXPECT_DOUBLE_EQ(double(f.size()) * f.mass, double(particles) * f.mass);
    EXPECT_EQ(world.stats().wall_corrections, 0);  // the boundary particles alone held it
    return s_surface / expect_surface - 1.0;
}

TEST(Hydrostatic, BottomPressureAndDensityAfterSettling) {
    expect_settled_hydrostatic(tank_with(""));
}

// The continuity density with Fourtakas et al. 2019's diffusion holds the same balance, to the
// same tolerances but one (Molteni & Colagrossi's term as published does not: its bottom
// pressure reads 9 % low, docs/scene-format.md).
TEST(Hydrostatic, DiffusedContinuityDensityKeepsTheBalance) {
    expect_settled_hydrostatic(tank_with(R"(, "density_diffusion": 0.1)"), false);
}

// The known gap: with the diffused density the face across the surface reads high, not within
// the 15 % of the test above. The top layers carry pressure here (their density is carried,
// not summed short of the neighbours they lack), and the symmetric pressure term's
// p_i sum_j V_j grad W_ij, which does not vanish at the surface, holds them up with a smaller
// pressure gradient than rho0 g (docs/validation.md). Held between the 15 % and 20 %: past
// either end the figure has moved, and the docs with it.
TEST(Hydrostatic, DiffusedDensitySurfaceFaceKnownGap) {
    const double error =
        expect_settled_hydrostatic(tank_with(R"(, "density_diffusion": 0.1)"), false);
    EXPECT_GT(error, 0.15);
    EXPECT_LT(error, 0.20);
}

}  // namespace
}  // namespace buoy
