// The continuity density: its rate is the time derivative of the summed density (walls and
// bodies included), its diffusion keeps a still column's hydrostatic profile, and the scene
// keys select it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/wcsph_stages.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

// The summed density of `fluid` at its positions (the world's walls as they are), and with
// `rate` the continuity density's rate there.
ParticleFloats summed_density(const Simulation& world, FluidState fluid,
                              ParticleFloats* rate = nullptr) {
    NeighbourSets sets = world.neighbour_sets();
    sets.continuity = {};
    if (rate) {
        rate->assign(fluid.size(), 0.0f);
        sets.continuity = {world.fluid().density.data(), rate->data()};
    }
    BoundaryParticles walls = world.boundary();
    compute_fluid_and_wall_density(sets, world.params(), fluid, walls, &world.wall_share());
    return fluid.density;
}

// d/dt of sum_j m W_ij + sum_b psi_b W_ib, by central differences of the positions moved
// along their velocities, against the rate the density pass gives (no diffusion): the same
// to the differences' rounding, with the fluid pairs and the walls.
TEST(Continuity, RateIsTheTimeDerivativeOfTheSummedDensity) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
    def.solver.density = DensityMethod::Continuity;
    def.emitters.clear();
    Simulation world(def, testing::test_options());
    for (int i = 0; i < 150; ++i) world.step();  // the front is on the floor, fast
    world.refresh();
    ParticleFloats rate;
    summed_density(world, world.fluid(), &rate);

    // Long enough that the float sums' rounding, which the difference divides by 2 dt, is small
    // beside the rate; the error falls as 1 / dt up to twice this, so truncation is not yet felt.
    const float dt = 2e-4f;
    FluidState ahead = world.fluid(), behind = world.fluid();
    for (size_t i = 0; i < ahead.size(); ++i) {
        ahead.x[i] += dt * ahead.vx[i], ahead.y[i] += dt * ahead.vy[i];
        ahead.z[i] += dt * ahead.vz[i];
        behind.x[i] -= dt * behind.vx[i], behind.y[i] -= dt * behind.vy[i];
        behind.z[i] -= dt * behind.vz[i];
    }
    const ParticleFloats plus = summed_density(world, ahead);
    const ParticleFloats minus = summed_density(world, behind);
    double worst = 0.0, scale = 0.0;
    for (size_t i = 0; i < rate.size(); ++i) {
        const double difference = (double(plus[i]) - double(minus[i])) / (2.0 * dt);
        worst = std::max(worst, std::abs(difference - double(rate[i])));
        scale = std::max(scale, std::abs(double(rate[i])));
    }
    std::printf("continuity: largest rate %.4g kg/m^3/s, largest difference %.3g\n", scale, worst);
    EXPECT_GT(scale, 100.0);  // a flow that compresses and expands
    EXPECT_LT(worst, 0.01 * scale);
}

}  // namespace
}  // namespace buoy
