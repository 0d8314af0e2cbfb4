// Surface tension: a weightless cube of fluid rounds off.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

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

// Laplace's law: a resting weightless drop of radius R holds a pressure 2 sigma / R above the
// air's (0 here: the equation of state's zero, at the free surface). The drop: a ball of
// lattice points, spacing s, at rest, with CSF surface tension and otherwise default settings
// but for mu = 0.05 Pa s, which damps its first ringing. The pressure inside: the mean over the
// particles within R / 2 of the centroid, averaged over every step of a window after it has
// settled.
struct LaplaceDrop {
    size_t particles = 0;
    double radius = 0.0;           // from the particles' volume [m]
    double inside = 0.0;           // mean pressure within R / 2 [Pa]
    double gyration_spread = 0.0;  // (max - min) / mean of the radius of gyration over the window
};

double radius_of_gyration(const FluidState& f) {
    const auto c = testing::centroid(f);
    double sum = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const double dx = f.x[i] - c[0], dy = f.y[i] - c[1], dz = f.z[i] - c[2];
        sum += dx * dx + dy * dy + dz * dz;
    }
    return std::sqrt(sum / double(f.size()));
}

LaplaceDrop laplace_drop(const std::string& method, double sigma, double radius, double spacing,
                         double settle, double window) {
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"method": "%s", "particle_spacing": %g, "viscosity": 0.05, "gravity": [0, 0, 0],
                 "surface_tension": {"model": "csf", "sigma": %g}},
      "container": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
      "fluid": [{"sphere": {"centre": [0.05, 0.05, 0.05], "radius": %g}}]})",
                  method.c_str(), spacing, sigma, radius);
    Simulation w = testing::world_from(json);
    LaplaceDrop out;
    out.particles = w.fluid().size();
    const double volume = double(w.fluid().size()) * std::pow(spacing, 3);
    out.radius = std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
    testing::run_until(w, settle);
    // Every step of the window: DFSPH's pressure is the step's impulse, which varies from one
    // step to the next by about half its mean, so only its average over many steps is the
    // drop's pressure.
    double sum = 0.0, gmin = 1e30, gmax = 0.0, gsum = 0.0;
    long samples = 0;
    testing::run_until(w, settle + window, [&](const Simulation& s) {
        const FluidState& f = s.fluid();
        const auto c = testing::centroid(f);
        double p = 0.0;
        long n = 0;
        for (size_t i = 0; i < f.size(); ++i) {
            const double dx = f.x[i] - c[0], dy = f.y[i] - c[1], dz = f.z[i] - c[2];
            if (dx * dx + dy * dy + dz * dz < 0.25 * out.radius * out.radius)
                p += f.pressure[i], ++n;
        }
        sum += p / double(n);
        const double g = radius_of_gyration(f);
        gmin = std::min(gmin, g), gmax = std::max(gmax, g), gsum += g;
        ++samples;
    });
    out.inside = sum / double(samples);
    out.gyration_spread = (gmax - gmin) / (gsum / double(samples));
    return out;
}

// Prints the drop's figures; returns Laplace's 2 sigma / R.
double report(const char* method, double sigma, const LaplaceDrop& d) {
    const double laplace = 2.0 * sigma / d.radius;
    std::printf(
        "%s, %zu particles, sigma %.2f N/m, R %.4f m: inside %.2f Pa, Laplace 2 sigma / R %.2f Pa "
        "(%+.1f %%); radius of gyration within %.3f %%\n",
        method, d.particles, sigma, d.radius, d.inside, laplace, 100.0 * (d.inside / laplace - 1.0),
        100.0 * d.gyration_spread);
    return laplace;
}

// CSF under WCSPH (its default density with CSF, the continuity density): within 5 % of
// Laplace's jump for two radii and two sigmas, and the drop stays round.
TEST(SurfaceTension, CsfDropHoldsLaplacesPressure) {
    for (const double sigma : {0.1, 0.3})
        for (const double radius : {0.012, 0.016}) {
            const LaplaceDrop d = laplace_drop("wcsph", sigma, radius, 0.001, 0.05, 0.03);
            const double laplace = report("WCSPH", sigma, d);
            EXPECT_NEAR(d.inside, laplace, 0.05 * laplace) << "sigma " << sigma << " R " << radius;
            EXPECT_LT(d.gyration_spread, 0.01) << "sigma " << sigma << " R " << radius;
        }
}

// Under DFSPH the pressure is the one its solvers apply, p = kappa rho^2, averaged over every
// step of 0.1 s. Known gap: it reads high (docs/validation.md, "Surface tension"), most of all
// for the larger drop; the smaller drop at sigma 0.3 is within the 5 % of the test above. The
// target is that 5 % for every drop; the band holds the largest excess of the four, 14.7 to
// 15.1 % over the SIMD paths, between 10 and 20 %, so that a change past it in either
// direction fails here and moves the figure into the docs. No drop reads below Laplace's by
// more than 5 %.
TEST(SurfaceTension, CsfDropUnderDfsphKnownGap) {
    double worst = -1.0;
    for (const double sigma : {0.1, 0.3})
        for (const double radius : {0.012, 0.016}) {
            const LaplaceDrop d = laplace_drop("dfsph", sigma, radius, 0.001, 0.05, 0.1);
            const double laplace = report("DFSPH", sigma, d);
            worst = std::max(worst, d.inside / laplace - 1.0);
            EXPECT_GT(d.inside, 0.95 * laplace) << "sigma " << sigma << " R " << radius;
            EXPECT_LT(d.gyration_spread, 0.01) << "sigma " << sigma << " R " << radius;
        }
    std::printf("DFSPH: the largest excess over Laplace %+.1f %% (target 5 %%)\n", 100.0 * worst);
    EXPECT_GT(worst, 0.10);
    EXPECT_LT(worst, 0.20);
}

// Akinci et al. 2013's pairwise forces pull a weightless cube into a ball: a 20 mm cube at
// 1.5 mm spacing (2,197 particles), gamma 1, mu 0.05 Pa s, WCSPH. After 1 s the farthest
// particle in each of 400 directions (cones of 12 degrees about a Fibonacci sphere's points)
// lies within 2 % of the nearest such one, less one spacing of roughness; and no two particles
// ever come closer than half a spacing (no clumping), sampled every 0.05 s.
TEST(SurfaceTension, AkinciPullsACubeIntoABall) {
    const double s = 0.0015, side = 0.02;
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"particle_spacing": %g, "viscosity": 0.05, "gravity": [0, 0, 0],
                 "surface_tension": {"model": "akinci2013", "gamma": 1}},
      "container": {"min": [0, 0, 0], "max": [0.04, 0.04, 0.04]},
      "fluid": [{"box": {"min": [%g, %g, %g], "max": [%g, %g, %g]}}]})",
                  s, 0.02 - side / 2, 0.02 - side / 2, 0.02 - side / 2, 0.02 + side / 2,
                  0.02 + side / 2, 0.02 + side / 2);
    Simulation w = testing::world_from(json);
    constexpr int kDirections = 400;
    std::vector<std::array<double, 3>> directions;
    for (int k = 0; k < kDirections; ++k) {
        const double polar = std::acos(1.0 - 2.0 * (k + 0.5) / kDirections);
        const double azimuth = std::numbers::pi * (1.0 + std::sqrt(5.0)) * (k + 0.5);
        directions.push_back({std::cos(azimuth) * std::sin(polar),
                              std::sin(azimuth) * std::sin(polar), std::cos(polar)});
    }
    const double cone = std::cos(12.0 * std::numbers::pi / 180.0);
    double closest = 1e30;
    for (int k = 1; k <= 20; ++k) {
        testing::run_until(w, 0.05 * k);
        const FluidState& f = w.fluid();
        for (size_t i = 0; i < f.size(); ++i)
            for (size_t j = i + 1; j < f.size(); ++j) {
                const double dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j], dz = f.z[i] - f.z[j];
                closest = std::min(closest, dx * dx + dy * dy + dz * dz);
            }
    }
    closest = std::sqrt(closest);
    const FluidState& f = w.fluid();
    const auto c = testing::centroid(f);
    std::vector<double> farthest(kDirections, 0.0);
    for (size_t i = 0; i < f.size(); ++i) {
        const double d[3] = {f.x[i] - c[0], f.y[i] - c[1], f.z[i] - c[2]};
        const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < kDirections; ++k) {
            const auto& u = directions[size_t(k)];
            if (d[0] * u[0] + d[1] * u[1] + d[2] * u[2] > cone * r)
                farthest[size_t(k)] = std::max(farthest[size_t(k)], r);
        }
    }
    const auto [lo, hi] = std::minmax_element(farthest.begin(), farthest.end());
    const double radius = std::cbrt(3.0 * double(f.size()) * s * s * s / (4.0 * std::numbers::pi));
    std::printf(
        "%zu particles after 1 s: farthest per direction %.3f to %.3f R (spread less one "
        "spacing: %+.2f %% of the smallest); closest pair ever %.3f spacings\n",
        f.size(), *lo / radius, *hi / radius, 100.0 * (*hi - *lo - s) / *lo, closest / s);
    EXPECT_LE(*hi - *lo - s, 0.02 * *lo);
    EXPECT_GE(closest, 0.5 * s);
}

// Akinci's adhesion between the fluid and a body acts both ways (Newton's third law pair by
// pair): a weightless drop beside a free ball of water's density pulls the ball as hard as the
// ball pulls it, so the total momentum stays zero; and `bodies[i].adhesion` 0 overrides the
// walls' beta for that body, so that the run is the one without adhesion. The drop: a 20 mm cube at
// 2 mm spacing (1,000 particles), a spacing from the ball of radius 20 mm, gamma 1, beta 2, 0.2 s.
struct AdhesionPull {
    double ball = 0.0;   // the ball's momentum towards the drop at the end [kg m/s]
    double drift = 0.0;  // the largest |total momentum| over the run [kg m/s]
};
AdhesionPull adhesion_pull(double walls_beta, std::optional<double> ball_beta) {
    const double s = 0.002;
    const std::string ball_key =
        ball_beta ? ", \"adhesion\": " + std::to_string(*ball_beta) : std::string();
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"particle_spacing": %g, "viscosity": 0.01, "gravity": [0, 0, 0],
                 "surface_tension": {"model": "akinci2013", "gamma": 1, "adhesion": %g}},
      "container": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]},
      "fluid": [{"box": {"min": [0.122, 0.09, 0.09], "max": [0.142, 0.11, 0.11]}}],
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.02, "density": 1000,
                  "position": [0.1, 0.1, 0.1]%s}]})",
                  s, walls_beta, ball_key.c_str());
    Simulation w = testing::world_from(json);
    AdhesionPull pull;
    for (int k = 1; k <= 10; ++k) {
        testing::run_until(w, 0.02 * k);
        pull.drift = std::max(pull.drift, glm::length(testing::total_momentum(w)));
    }
    pull.ball = double(w.bodies().mass(0)) * double(w.bodies().state(0).velocity.x);
    return pull;
}

TEST(SurfaceTension, AkinciAdhesionPullsBodiesBothWays) {
    const AdhesionPull own = adhesion_pull(0.0, 2.0);
    const AdhesionPull walls = adhesion_pull(2.0, std::nullopt);
    const AdhesionPull off = adhesion_pull(2.0, 0.0);
    const AdhesionPull none = adhesion_pull(0.0, std::nullopt);
    std::printf(
        "ball's momentum towards the drop after 0.2 s (largest |total|): beta 2 of its own "
        "%.3e kg m/s (%.1e), the walls' beta 2 %.3e (%.1e), its own 0 beside the walls' 2 "
        "%.3e (%.1e), none %.3e (%.1e)\n",
        own.ball, own.drift, walls.ball, walls.drift, off.ball, off.drift, none.ball, none.drift);
    // The contact's pressure pushes the ball away; the adhesion pulls it back.
    EXPECT_GT(own.ball - none.ball, 0.5 * std::abs(none.ball));
    const double pull = own.ball - none.ball;
    EXPECT_LT(own.drift, 0.01 * pull);  // the pull on the ball is the pull on the drop
    EXPECT_NEAR(walls.ball, own.ball, 1e-6 * std::abs(pull));  // the same beta, from the walls'
    EXPECT_EQ(off.ball, none.ball);                            // its own 0: no pull, exactly
    EXPECT_LT(off.drift, 0.01 * pull);
}

// The contact angle of a spherical cap of this volume whose centroid lies zbar above its base:
// the cap of angle theta has radius R = cbrt(3 V / (pi (1 - cos)^2 (2 + cos))), height
// H = R (1 - cos theta) and centroid H (4R - H) / (4 (3R - H)) above the base, which grows
// with theta; solved by bisection.
double cap_contact_angle(double volume, double zbar) {
    auto centroid = [&](double theta) {
        const double c = std::cos(theta);
        const double r = std::cbrt(3.0 * volume / (std::numbers::pi * (1 - c) * (1 - c) * (2 + c)));
        const double h = r * (1 - c);
        return h * (4 * r - h) / (4 * (3 * r - h));
    };
    double lo = 1e-3, hi = std::numbers::pi - 1e-3;
    for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (centroid(mid) < zbar ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi) * 180.0 / std::numbers::pi;
}

// Akinci's adhesion wets the floor: a drop of radius 5 mm at 1 mm spacing (552 particles)
// released onto it, gamma 5, mu 0.05 Pa s, gravity, WCSPH. Its contact angle, from the
// spherical cap of its volume (particles x s^3) and its centroid's height, averaged over 0.3
// to 0.5 s (it settles within 0.2 s), falls as beta grows: above 90 degrees without adhesion,
// below 60 at the largest beta tested. The height of its top particle gives a second cap,
// reported only (its one particle makes it coarse).
struct Wetting {
    double angle = 0.0;         // from the centroid [degrees]
    double height_angle = 0.0;  // from the top particle's height [degrees]
};
Wetting wetting_angle(double beta) {
    const double s = 0.001, radius = 0.005;
    char json[1024];
    std::snprintf(json, sizeof json, R"({
      "solver": {"particle_spacing": %g, "viscosity": 0.05,
                 "surface_tension": {"model": "akinci2013", "gamma": 5, "adhesion": %g}},
      "container": {"min": [0, 0, 0], "max": [0.04, 0.02, 0.04]},
      "fluid": [{"sphere": {"centre": [0.02, %g, 0.02], "radius": %g}}]})",
                  s, beta, radius + 0.5 * s, radius);
    Simulation w = testing::world_from(json);
    const double volume = double(w.fluid().size()) * s * s * s;
    Wetting result;
    for (int k = 3; k <= 5; ++k) {
        testing::run_until(w, 0.1 * k);
        const FluidState& f = w.fluid();
        const double top = *std::max_element(f.y.begin(), f.y.end()) + 0.5 * s;
        const double cap_radius = volume / (std::numbers::pi * top * top) + top / 3;
        result.angle += cap_contact_angle(volume, testing::centroid(f)[1]) / 3;
        result.height_angle += std::acos(1 - top / cap_radius) * 180.0 / std::numbers::pi / 3;
    }
    return result;
}

TEST(Wetting, ContactAngleFallsAsAdhesionGrows) {
    const std::array<double, 3> betas = {0.0, 20.0, 60.0};
    std::array<Wetting, 3> drops;
    for (size_t k = 0; k < betas.size(); ++k) {
        drops[k] = wetting_angle(betas[k]);
        std::printf("beta %4.0f: contact angle %.1f degrees (from the top's height %.1f)\n",
                    betas[k], drops[k].angle, drops[k].height_angle);
    }
    EXPECT_GT(drops[0].angle, 90.0);
    EXPECT_LT(drops[1].angle, drops[0].angle);
    EXPECT_LT(drops[2].angle, drops[1].angle);
    EXPECT_LT(drops[2].angle, 60.0);
}

}  // namespace
}  // namespace buoy
