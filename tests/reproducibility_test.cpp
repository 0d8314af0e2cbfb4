// The same scene gives bitwise-identical states, run twice and with 1 or 2 threads.
#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <string>
#include <vector>

#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

struct Snapshot {
    ParticleFloats x, y, z, vx, vy, vz, density;
    std::vector<uint32_t> id;
    double time = 0.0;
    ParticleFloats bodies;  // position, orientation, velocities of each body
};

Snapshot run(int threads, int steps, const std::string& scene = "small_dam.json",
             const std::string& coupling = "") {
    omp_set_num_threads(threads);
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/" + scene);
    if (coupling == "impulse") def.coupling.method = CouplingMethod::Impulse;
    if (coupling == "dfsph") {  // the divergence-free solver, pressure coupling
        def.solver.method = "dfsph";
        def.solver.time_step_max = 0.003f;
    }
    if (coupling == "akinci") {  // Akinci et al. 2013's surface tension and adhesion
        def.solver.surface_tension = 1.0f;
        def.solver.adhesion = 1.0f;
        def.solver.surface_tension_model = SurfaceTensionModel::Akinci2013;
    }
    if (coupling == "csf" || coupling == "csf-dfsph") {  // CSF surface tension
        def.solver.surface_tension = 0.0728f;
        def.solver.surface_tension_model = SurfaceTensionModel::Csf;
        def.solver.density = DensityMethod::Continuity;
        if (coupling == "csf-dfsph") {
            def.solver.method = "dfsph";
            def.solver.density = DensityMethod::Summation;
            def.solver.time_step_max = 0.003f;
        }
    }
    if (coupling == "switch") {  // Morris & Monaghan's artificial viscosity switch
        def.solver.viscosity_switch = ViscositySwitchDef{0.0f, 0.2f, 0.2f};
        def.solver.density = DensityMethod::Summation;
    }
    if (coupling == "diffusion") {  // WCSPH with the diffused continuity density
        def.solver.density = DensityMethod::Continuity;
        def.solver.density_diffusion.delta = 0.1f;
    }
    Simulation world(def, testing::test_options());
    for (int i = 0; i < steps; ++i) world.step();
    world.refresh();
    const FluidState& f = world.fluid();
    Snapshot s{f.x, f.y, f.z, f.vx, f.vy, f.vz, f.density, f.id, world.time(), {}};
    for (size_t k = 0; k < world.bodies().size(); ++k) {
        const BodyState& b = world.bodies().state(k);
        for (float v : {b.position.x, b.position.y, b.position.z, b.orientation.w, b.orientation.x,
                        b.orientation.y, b.orientation.z, b.velocity.x, b.velocity.y, b.velocity.z,
                        b.angular_velocity.x, b.angular_velocity.y, b.angular_velocity.z})
            s.bodies.push_back(v);
    }
    return s;
}

template <class T, class A>
bool bitwise_equal(const std::vector<T, A>& a, const std::vector<T, A>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_identical(const Snapshot& a, const Snapshot& b) {
    EXPECT_EQ(a.time, b.time);
    EXPECT_TRUE(bitwise_equal(a.id, b.id));
    EXPECT_TRUE(bitwise_equal(a.x, b.x));
    EXPECT_TRUE(bitwise_equal(a.y, b.y));
    EXPECT_TRUE(bitwise_equal(a.z, b.z));
    EXPECT_TRUE(bitwise_equal(a.vx, b.vx));
    EXPECT_TRUE(bitwise_equal(a.vy, b.vy));
    EXPECT_TRUE(bitwise_equal(a.vz, b.vz));
    EXPECT_TRUE(bitwise_equal(a.density, b.density));
    EXPECT_TRUE(bitwise_equal(a.bodies, b.bodies));
}

TEST(Reproducibility, SameSceneTwiceAndAnyThreadCount) {
    const int steps = 300;  // long enough for the emitter to pour and particles to re-sort
    const Snapshot one = run(1, steps);
    ASSERT_GT(one.x.size(), 1000u);
    expect_identical(one, run(1, steps));
    expect_identical(one, run(2, steps));
    expect_identical(one, run(3, steps));
    // And it did move: this is not a frozen state.
    const Snapshot start = run(1, 0);
    EXPECT_FALSE(bitwise_equal(start.x, one.x));
}

// Bodies: the per-body force and torque sums and Bullet must not depend on the threads either.
TEST(Reproducibility, BodiesAnyThreadCountBothCouplings) {
    for (const std::string coupling : {"pressure", "impulse"}) {
        SCOPED_TRACE(coupling);
        const int steps = 200;
        const Snapshot one = run(1, steps, "small_bodies.json", coupling);
        ASSERT_EQ(one.bodies.size(), 2u * 13u);
        expect_identical(one, run(2, steps, "small_bodies.json", coupling));
        expect_identical(one, run(3, steps, "small_bodies.json", coupling));
        const Snapshot start = run(1, 0, "small_bodies.json", coupling);
        EXPECT_FALSE(bitwise_equal(start.bodies, one.bodies));
    }
}

// The continuity density and its diffusion: its rates are summed like the accelerations (in
// blocks and columns fixed by the grid), so the threads change nothing; with a nozzle pouring
// new particles in (small_dam.json), and with bodies.
TEST(Reproducibility, ContinuityDensityAnyThreadCount) {
    for (const std::string scene : {"small_dam.json", "small_bodies.json"}) {
        SCOPED_TRACE(scene);
        const int steps = 200;
        const Snapshot one = run(1, steps, scene, "diffusion");
        expect_identical(one, run(2, steps, scene, "diffusion"));
        expect_identical(one, run(3, steps, scene, "diffusion"));
        // It is another density from the summed one.
        EXPECT_FALSE(bitwise_equal(run(1, steps, scene).density, one.density));
    }
}

// Morris & Monaghan's switch: each particle's alpha is advanced from its own density rate,
// summed like the continuity density's, and travels with it through the re-sort; with a
// nozzle (small_dam.json: new particles start at alpha_min) and with bodies.
TEST(Reproducibility, ViscositySwitchAnyThreadCount) {
    for (const std::string scene : {"small_dam.json", "small_bodies.json"}) {
        SCOPED_TRACE(scene);
        const int steps = 200;
        const Snapshot one = run(1, steps, scene, "switch");
        expect_identical(one, run(2, steps, scene, "switch"));
        expect_identical(one, run(3, steps, scene, "switch"));
        EXPECT_FALSE(bitwise_equal(run(1, steps, scene).x, one.x));  // the switch acted
    }
}

// CSF's and Akinci's surface tension: each particle's normal, curvature and force are its own
// sums over its neighbours in the grid's order, so the threads change nothing; with bodies,
// under both methods (CSF) and with adhesion (Akinci).
TEST(Reproducibility, SurfaceTensionModelsAnyThreadCount) {
    for (const std::string method : {"csf", "csf-dfsph", "akinci"}) {
        SCOPED_TRACE(method);
        const int steps = method == "csf-dfsph" ? 40 : 150;
        const Snapshot one = run(1, steps, "small_bodies.json", method);
        expect_identical(one, run(2, steps, "small_bodies.json", method));
        expect_identical(one, run(3, steps, "small_bodies.json", method));
        EXPECT_FALSE(bitwise_equal(
            run(1, steps, "small_bodies.json", method == "csf-dfsph" ? "dfsph" : "").x, one.x));
    }
}

// DFSPH: its iterations are Jacobi sweeps (each reads the last sweep's values only) and its
// error sums fixed-chunk reductions, so the thread count changes nothing either.
TEST(Reproducibility, DfsphAnyThreadCount) {
    const int steps = 40;
    const Snapshot one = run(1, steps, "small_bodies.json", "dfsph");
    expect_identical(one, run(2, steps, "small_bodies.json", "dfsph"));
    expect_identical(one, run(3, steps, "small_bodies.json", "dfsph"));
    EXPECT_FALSE(bitwise_equal(run(1, 0, "small_bodies.json", "dfsph").x, one.x));
}

}  // namespace
}  // namespace buoy
