// A shaken tank (container.motion, boundary/tank_motion.hpp): the motion itself, and the
// tank's frame it is simulated in (free bodies stay still in the world while the tank moves).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "boundary/tank_motion.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

TankMotionDef shake(double amplitude, double frequency, double start, double cycles) {
    TankMotionDef m;
    m.axis = glm::dvec3(0.6, 0.8, 0.0);
    m.amplitude = amplitude, m.frequency = frequency, m.start = start, m.cycles = cycles;
    return m;
}

TEST(TankMotion, FirstSloshingFrequencyIsLinearTheorys) {
    // The validation tank of tests/sloshing_test.cpp: L = 0.4 m, h = 0.12 m, T = 0.8342 s.
    EXPECT_NEAR(1.0 / first_sloshing_frequency(0.4, 0.12, 9.81), 0.8342, 5e-4);
    // Deep water, omega^2 = g k, and shallow water, omega = k sqrt(g h) (the long-wave speed).
    const double k = std::numbers::pi / 2.0;
    EXPECT_NEAR(2.0 * std::numbers::pi * first_sloshing_frequency(2.0, 50.0, 9.81),
                std::sqrt(9.81 * k), 1e-9);
    EXPECT_NEAR(2.0 * std::numbers::pi * first_sloshing_frequency(2.0, 0.001, 9.81),
                k * std::sqrt(9.81 * 0.001), 1e-6);
}

TEST(TankMotion, StartsAndEndsAtRestAndItsRatesAreItsDerivatives) {
    const TankMotionDef m = shake(0.02, 1.5, 0.4, 2.5);  // ends at 0.4 + 2.5 / 1.5 s
    const double end = 0.4 + 2.5 / 1.5;
    for (double t : {0.0, 0.2, 0.4}) {
        EXPECT_EQ(tank_displacement(m, t), glm::dvec3(0.0)) << t;
        EXPECT_EQ(tank_velocity(m, t), glm::dvec3(0.0)) << t;
    }
    // Half a period short of whole ones: it ends at the far turning point, 2 A along the axis.
    for (double t : {end, end + 0.5, end + 100.0}) {
        EXPECT_NEAR(glm::length(tank_displacement(m, t) - 0.04 * m.axis), 0.0, 1e-12) << t;
        EXPECT_NEAR(glm::length(tank_velocity(m, t)), 0.0, 1e-12) << t;
    }
    EXPECT_EQ(tank_acceleration(m, end + 0.1), glm::dvec3(0.0));
    // Central differences of the displacement give the velocity, of the velocity the
    // acceleration (error h^2 / 6 of the third derivative: A w^3 h^2 / 6 = 1.5e-8 at h = 1e-5).
    const double h = 1e-5;
    for (double t = 0.41; t < end - 0.01; t += 0.0371) {
        const glm::dvec3 v = (tank_displacement(m, t + h) - tank_displacement(m, t - h)) / (2 * h);
        const glm::dvec3 a = (tank_velocity(m, t + h) - tank_velocity(m, t - h)) / (2 * h);
        EXPECT_NEAR(glm::length(v - tank_velocity(m, t)), 0.0, 1e-6) << t;
        EXPECT_NEAR(glm::length(a - tank_acceleration(m, t)), 0.0, 1e-4) << t;
    }
    const double w = 2 * std::numbers::pi * 1.5;
    EXPECT_DOUBLE_EQ(m.peak_speed(), 0.02 * w);
    EXPECT_DOUBLE_EQ(m.peak_acceleration(), 0.02 * w * w);
}

TEST(TankMotion, EffectiveGravityIsGravityLessTheTanksAcceleration) {
    ContainerDef still;
    EXPECT_EQ(effective_gravity(still, {0.0f, -9.81f, 0.0f}, 0.3), glm::vec3(0.0f, -9.81f, 0.0f));
    ContainerDef shaken;
    shaken.motion = shake(0.01, 2.0, 0.0, 1.0);
    for (double t : {0.0, 0.1, 0.3, 0.45}) {
        const glm::dvec3 expected =
            glm::dvec3(0.0, -9.81f, 0.0) - tank_acceleration(*shaken.motion, t);
        const glm::vec3 g = effective_gravity(shaken, {0.0f, -9.81f, 0.0f}, t);
        EXPECT_NEAR(glm::length(glm::dvec3(g) - expected), 0.0, 1e-5) << t;
    }
}

// No fluid; fixed dt 0.5 ms. In the world a free body only falls: in the tank's frame it moves
// by -d(t) besides. The tank swings 50 mm at 2 Hz for 1 s from t = 0.1 s (peak 0.63 m/s,
// 7.9 m/s^2, along x and y). An explicit step takes the tank's acceleration at its start, so
// the jump from 0 to A w^2 as the shaking starts is felt for the whole first step: the body
// drifts by dt A w^2 / 2 per second along the axis (2.0 mm over the shaking), until the jump
// back at the end cancels it. That drift is part of the expected position; what remains is
// bounded by dt times the tank's speed over 2 (0.16 mm) and asserted within 0.3 mm.
TEST(TankMotion, AFreeBodyStaysStillInTheWorldWhileTheTankShakes) {
    const double dt = 0.0005;
    Simulation w(parse_scene(R"({
      "solver": {"particle_spacing": 0.05, "time_step": {"mode": "fixed", "fixed": 0.0005}},
      "container": {"min": [0, 0, 0], "max": [1, 8, 1],
                    "motion": {"axis": [0.6, 0.8, 0], "amplitude": 0.05, "frequency": 2,
                               "start": 0.1, "cycles": 2}},
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.05, "density": 800,
                  "position": [0.5, 7.5, 0.5]},
                 {"name": "crate", "shape": "box", "size": [0.1, 0.2, 0.1], "density": 300,
                  "position": [0.25, 7.0, 0.25]}]
    })",
                             "tank-test"),
                 testing::test_options());
    const TankMotionDef& m = *w.def().container.motion;
    double worst = 0.0;
    // Up to 1.15 s: the crate reaches the floor at about 1.19 s.
    for (double t = 0.05; t <= 1.15 + 1e-9; t += 0.05) {
        while (w.time() < t - 1e-12) w.step(t - w.time());
        // Symplectic Euler's fall is g dt t / 2 long (tests/bodies_test.cpp).
        const double fallen = 0.5 * 9.81 * t * t + 0.5 * 9.81 * dt * t;
        const double shaken = std::clamp(t, m.start, m.start + *m.cycles / m.frequency) - m.start;
        const glm::dvec3 drift = -0.5 * dt * m.peak_acceleration() * shaken * m.axis;
        for (size_t k = 0; k < 2; ++k) {
            const glm::dvec3 start(w.def().bodies[k].position);
            const glm::dvec3 at =
                glm::dvec3(w.bodies().state(k).position) + tank_displacement(m, w.time());
            const double off = glm::length(at - (start - glm::dvec3(0.0, fallen, 0.0) + drift));
            worst = std::max(worst, off);
            EXPECT_LT(off, 3e-4) << w.bodies().def(k).name << " at t = " << t;
        }
    }
    std::printf("shaken tank: free bodies within %.2e m of their world-frame fall\n", worst);
}

}  // namespace
}  // namespace buoy
