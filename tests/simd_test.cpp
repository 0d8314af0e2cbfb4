// The SIMD neighbour sums agree with the scalar reference on every target this CPU runs:
// the same state in, density, boundary density and accelerations out within 1e-5 relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bodies/pressure_coupling.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "sph/simd/neighbour_sums_simd.hpp"
#include "sph/simd/simd_mode.hpp"
#include "sph/surface_tension.hpp"

namespace buoy {
namespace {

constexpr double kTolerance = 1e-5;

// Options with the scalar reference loops.
ExecutionOptions scalar_options() {
    ExecutionOptions options;
    options.simd = SimdChoice::scalar_loops();
    return options;
}

// A world in motion with every term on: surface tension (unless told otherwise), artificial
// viscosity, no-slip walls and bodies, a ball and a box; stepped with the scalar reference.
Simulation moving_world(KernelPair pair, const std::string& scene = "small_bodies.json",
                        int steps = 60, float surface_tension = 0.0728f,
                        float density_diffusion = -1.0f, bool viscosity_switch = false) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/" + scene);
    if (viscosity_switch) def.solver.viscosity_switch = ViscositySwitchDef{0.0f, 0.3f, 0.2f};
    if (density_diffusion >= 0.0f) {
        def.solver.density = DensityMethod::Continuity;
        def.solver.density_diffusion.delta = density_diffusion;
    }
    def.solver.kernel = pair;
    def.solver.surface_tension = surface_tension;
    def.solver.viscosity = 0.01f;
    def.container.slip = Slip::NoSlip;
    def.coupling.slip = Slip::NoSlip;
    Simulation world(def, scalar_options());
    for (int i = 0; i < steps; ++i) world.step();
    world.refresh();
    return world;
}

// max_i |a_i - b_i| / |b_i| over the array (b_i is never near zero for densities).
double max_relative(const ParticleFloats& a, const ParticleFloats& b) {
    double worst = 0.0;
    for (size_t i = 0; i < b.size(); ++i)
        worst = std::max(worst, std::abs(double(a[i]) - double(b[i])) / std::abs(double(b[i])));
    return worst;
}

// max_i |a_i - b_i| / max_i |b_i| for the accelerations: the error relative to the field.
// Not per particle: a particle's acceleration is the near-cancellation of about 30 pressure
// terms each some 50 times larger than the sum (in a settled tank), so float rounding alone,
// whatever the order of summation, moves a small sum by 1e-5 of itself or more.
double max_relative_vector(const FluidState& a, const FluidState& b) {
    double worst = 0.0, scale = 0.0;
    for (size_t i = 0; i < b.size(); ++i) {
        const double dx = double(a.ax[i]) - b.ax[i], dy = double(a.ay[i]) - b.ay[i],
                     dz = double(a.az[i]) - b.az[i];
        worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
        scale = std::max(scale, std::sqrt(double(b.ax[i]) * b.ax[i] + double(b.ay[i]) * b.ay[i] +
                                          double(b.az[i]) * b.az[i]));
    }
    return worst / scale;
}

// The same for the continuity density's rates, a sum of terms that cancel as much.
double max_relative_field(const ParticleFloats& a, const ParticleFloats& b) {
    double worst = 0.0, scale = 0.0;
    for (size_t i = 0; i < b.size(); ++i) {
        worst = std::max(worst, std::abs(double(a[i]) - double(b[i])));
        scale = std::max(scale, std::abs(double(b[i])));
    }
    return worst / scale;
}

struct Outputs {
    FluidState fluid;
    BoundaryParticles walls, bodies;
    ParticleFloats density_rate;  // with continuity density
};

// Density, boundary densities and accelerations of the world's current state; the
// accelerations are computed from the reference's densities and pressures (given) so that
// each stage is compared on the same input.
Outputs evaluate(const Simulation& world, const FluidParams& params, const Outputs* reference) {
    Outputs out{world.fluid(), world.boundary(), world.bodies().particles().particles, {}};
    NeighbourSets sets = world.neighbour_sets();
    if (sets.continuity.on()) {  // the continuity density's rate, into this output's own array
        out.density_rate.assign(out.fluid.size(), 0.0f);
        sets.continuity.rate = out.density_rate.data();
    }
    // As the world's step computes them (the SIMD path: the fluid-wall and fluid-body pairs
    // once for both).
    compute_fluid_and_wall_density(sets, params, out.fluid, out.walls, &world.wall_share(),
                                   &out.bodies);
    FluidState forces_in = world.fluid();
    if (reference) {
        forces_in.density = reference->fluid.density;
        forces_in.pressure = reference->fluid.pressure;
    } else {
        compute_pressure(params, out.fluid.density, forces_in.pressure);
        forces_in.density = out.fluid.density;
    }
    compute_accelerations(sets, params, forces_in);
    out.fluid.ax = forces_in.ax, out.fluid.ay = forces_in.ay, out.fluid.az = forces_in.az;
    out.fluid.pressure = forces_in.pressure;
    return out;
}

void expect_every_target_agrees(const Simulation& world) {
    FluidParams params = world.params();
    params.simd = SimdChoice::scalar_loops();
    const Outputs scalar = evaluate(world, params, nullptr);
    const std::vector<int64_t> targets = simd_targets();
    ASSERT_FALSE(targets.empty());
    for (int64_t target : targets) {
        const std::string name = simd_target_name(target);
        SCOPED_TRACE(name);
        params.simd = SimdChoice::on_target(target);
        ASSERT_EQ(params.simd.name(), name);
        // The choice is the code that runs: the dispatch lands on that target's code.
        ASSERT_EQ(simd_dispatched_target(params.simd), target);
        const Outputs simd = evaluate(world, params, &scalar);
        EXPECT_LT(max_relative(simd.fluid.density, scalar.fluid.density), kTolerance);
        EXPECT_EQ(simd.fluid.neighbours, scalar.fluid.neighbours);
        EXPECT_LT(max_relative(simd.walls.density, scalar.walls.density), kTolerance);
        EXPECT_LT(max_relative(simd.bodies.density, scalar.bodies.density), kTolerance);
        EXPECT_LT(max_relative_vector(simd.fluid, scalar.fluid), kTolerance);
        ASSERT_EQ(simd.density_rate.size(), scalar.density_rate.size());
        const double rate = scalar.density_rate.empty()
                                ? 0.0
                                : max_relative_field(simd.density_rate, scalar.density_rate);
        EXPECT_LT(rate, kTolerance);
        std::printf(
            "  %s: density %.2e, walls %.2e, bodies %.2e, acceleration %.2e, density rate %.2e\n",
            name.c_str(), max_relative(simd.fluid.density, scalar.fluid.density),
            max_relative(simd.walls.density, scalar.walls.density),
            max_relative(simd.bodies.density, scalar.bodies.density),
            max_relative_vector(simd.fluid, scalar.fluid), rate);
    }
}

TEST(Simd, EveryTargetAgreesWithScalarCubic) {
    const Simulation world = moving_world(KernelPair::Cubic);
    ASSERT_GT(world.fluid().size(), 1000u);
    ASSERT_GT(world.bodies().particles().size(), 40u);
    expect_every_target_agrees(world);
}

TEST(Simd, EveryTargetAgreesWithScalarSpikyAndPoly6Spiky) {
    for (KernelPair pair : {KernelPair::Spiky, KernelPair::Poly6Spiky}) {
        SCOPED_TRACE(int(pair));
        expect_every_target_agrees(moving_world(pair));
    }
}

// Without surface tension the force sums take groups of up to 4 particles of a cell (2 with
// it, for the 7 sums each): both group sizes agree with the scalar loops.
TEST(Simd, EveryTargetAgreesWithScalarWithoutSurfaceTension) {
    const Simulation world = moving_world(KernelPair::Cubic, "small_bodies.json", 60, 0.0f);
    ASSERT_EQ(world.params().surface_tension, 0.0f);
    expect_every_target_agrees(world);
}

// The continuity density's rates from the density pass (velocity, walls', bodies' and
// diffusive terms), with and without surface tension, and without diffusion.
TEST(Simd, ContinuityDensityRatesAgreeWithScalar) {
    for (float sigma : {0.0f, 0.0728f}) {
        SCOPED_TRACE(sigma);
        const Simulation world =
            moving_world(KernelPair::Cubic, "small_bodies.json", 60, sigma, 0.1f);
        ASSERT_TRUE(world.params().continuity);
        ASSERT_GT(world.params().diffusion, 0.0f);
        expect_every_target_agrees(world);
    }
    const Simulation plain = moving_world(KernelPair::Spiky, "small_bodies.json", 60, 0.0f, 0.0f);
    ASSERT_EQ(plain.params().diffusion, 0.0f);
    ASSERT_TRUE(plain.neighbour_sets().continuity.on());
    expect_every_target_agrees(plain);
}

// Morris & Monaghan's switch: the density pass's rate without a carried density (the velocity
// terms alone) and the force pass's per-pair alpha_ij, with and without surface tension.
TEST(Simd, ViscositySwitchAgreesWithScalar) {
    for (float sigma : {0.0f, 0.0728f}) {
        SCOPED_TRACE(sigma);
        const Simulation world =
            moving_world(KernelPair::Cubic, "small_bodies.json", 60, sigma, -1.0f, true);
        const NeighbourSets sets = world.neighbour_sets();
        ASSERT_TRUE(sets.continuity.on());
        ASSERT_EQ(sets.continuity.density, nullptr);
        ASSERT_NE(sets.artificial_alpha, nullptr);
        const ParticleFloats& alpha = world.switch_alpha();
        ASSERT_GT(*std::max_element(alpha.begin(), alpha.end()), 0.01f);  // alpha varies
        expect_every_target_agrees(world);
    }
}

// Fewer fluid particles than one vector holds: the one-lane path.
TEST(Simd, SetsSmallerThanAVectorAgree) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
    def.fluid[0].box.max = def.fluid[0].box.min + glm::vec3(0.04f, 0.04f, 0.04f);  // 2 x 2 x 2
    def.emitters.clear();
    Simulation world(def, scalar_options());
    for (int i = 0; i < 20; ++i) world.step();
    world.refresh();
    ASSERT_EQ(world.fluid().size(), 8u);
    expect_every_target_agrees(world);
}

// DFSPH's passes: the factor alpha and one density-solve iteration (its density rates and
// pressure impulses, the pressure walls' included), on the same state, against the scalar
// reference.
TEST(Simd, DfsphPassesAgreeWithScalarOnEveryTarget) {
    const Simulation world = moving_world(KernelPair::Cubic);
    const NeighbourSets sets = world.neighbour_sets();
    FluidParams params = world.params();
    DfsphDef one_iteration;
    one_iteration.min_iterations = one_iteration.max_iterations = 1;
    one_iteration.warm_start = false;
    const float dt = 0.002f;
    struct Result {
        ParticleFloats alpha, dvx, dvy, dvz, wall_density;
        // Each particle's fluid neighbours, then its walls, in the order the pairs were stored.
        std::vector<std::vector<int32_t>> pair_lists;
        double error = 0.0;
    };
    ParticleFloats wall_density;  // the scalar path's, the same input for every path
    auto evaluate = [&] {
        FluidState fluid = world.fluid();
        DfsphState state;
        state.pressure_walls = true;  // the walls' rows and pairs too
        state.alpha_cap = state.walls.alpha_cap = kAlphaCapFactor * lattice_alpha(params);
        compute_density_and_factor(sets, params, fluid, state, &world.wall_share());
        // The solve on the same densities for every path (each path's own differ in the last
        // bits, and the solve's error is rho - rho0, about 1e-3 rho).
        fluid.density = world.fluid().density;
        if (!wall_density.empty()) state.walls.density = wall_density;
        Result r{state.alpha, {}, {}, {}, state.walls.density, {}, 0.0};
        for (size_t i = 0; i < fluid.size(); ++i) {
            const PairGradients::Block& b = PairGradients::block_of(state.pairs.blocks, i);
            std::vector<int32_t> list;
            for (size_t p = state.pairs.first[i]; p < state.pairs.last[i]; ++p)
                list.push_back(b.neighbour(p));
            list.push_back(-int32_t(state.pairs.split[i] - state.pairs.first[i]) - 1);
            r.pair_lists.push_back(std::move(list));
        }
        r.error = solve_density(params, dt, one_iteration, fluid, state).mean_error;
        for (size_t i = 0; i < fluid.size(); ++i) {
            r.dvx.push_back(fluid.vx[i] - world.fluid().vx[i]);
            r.dvy.push_back(fluid.vy[i] - world.fluid().vy[i]);
            r.dvz.push_back(fluid.vz[i] - world.fluid().vz[i]);
        }
        return r;
    };
    params.simd = SimdChoice::scalar_loops();
    const Result scalar = evaluate();
    wall_density = scalar.wall_density;
    double largest = 0.0;  // the correction field's scale
    for (size_t i = 0; i < scalar.dvx.size(); ++i)
        largest = std::max(largest, std::sqrt(double(scalar.dvx[i]) * scalar.dvx[i] +
                                              double(scalar.dvy[i]) * scalar.dvy[i] +
                                              double(scalar.dvz[i]) * scalar.dvz[i]));
    ASSERT_GT(largest, 0.0);
    ASSERT_GT(scalar.error, 0.0);
    for (int64_t target : simd_targets()) {
        const std::string name = simd_target_name(target);
        SCOPED_TRACE(name);
        params.simd = SimdChoice::on_target(target);
        const Result simd = evaluate();
        // The same pairs in the same order as the scalar gathering (the SIMD path packs each
        // candidate vector's pair lanes in lane order).
        ASSERT_EQ(simd.pair_lists.size(), scalar.pair_lists.size());
        size_t differing_lists = 0, pairs_seen = 0;
        for (size_t i = 0; i < scalar.pair_lists.size(); ++i) {
            differing_lists += simd.pair_lists[i] != scalar.pair_lists[i];
            pairs_seen += scalar.pair_lists[i].size() - 1;
        }
        EXPECT_EQ(differing_lists, 0u) << "of " << scalar.pair_lists.size() << " particles";
        EXPECT_GT(pairs_seen, 20 * scalar.pair_lists.size());  // a full neighbourhood each
        double worst_alpha = 0.0, worst_dv = 0.0;
        for (size_t i = 0; i < scalar.alpha.size(); ++i) {
            if (scalar.alpha[i] > 0.0f)
                worst_alpha =
                    std::max(worst_alpha,
                             std::abs(double(simd.alpha[i]) - scalar.alpha[i]) / scalar.alpha[i]);
            const double dx = double(simd.dvx[i]) - scalar.dvx[i],
                         dy = double(simd.dvy[i]) - scalar.dvy[i],
                         dz = double(simd.dvz[i]) - scalar.dvz[i];
            worst_dv = std::max(worst_dv, std::sqrt(dx * dx + dy * dy + dz * dz) / largest);
        }
        std::printf("  %s: dfsph alpha %.2e, correction %.2e, error %.2e\n", name.c_str(),
                    worst_alpha, worst_dv, std::abs(simd.error / scalar.error - 1.0));
        EXPECT_LT(worst_alpha, kTolerance);
        EXPECT_LT(worst_dv, kTolerance);
        EXPECT_NEAR(simd.error, scalar.error, kTolerance * scalar.error);
    }
}

// DFSPH's non-pressure accelerations over its stored fluid pairs (viscosity, artificial
// viscosity), with the walls' and bodies' no-slip terms added by their own passes, equal the
// scalar grid loop's with every pressure zero, within 1e-5 of the field.
// Gravity is left out so that the field compared is the viscous one alone.
TEST(Simd, DfsphNonPressureForcesFromThePairsAgreeWithTheGridPass) {
    const Simulation world = moving_world(KernelPair::Cubic, "small_bodies.json", 60, 0.0f);
    const NeighbourSets sets = world.neighbour_sets();
    FluidParams params = world.params();
    params.gravity = {0.0f, 0.0f, 0.0f};
    ASSERT_GT(params.artificial_viscosity, 0.0f);
    ASSERT_TRUE(params.no_slip && sets.body_no_slip && sets.has_bodies());
    auto evaluate = [&](bool expect_pairs) {
        FluidState fluid = world.fluid();
        DfsphState state;
        compute_density_and_factor(sets, params, fluid, state);
        fluid.density = world.fluid().density;  // the same input on every path
        EXPECT_EQ(compute_non_pressure_accelerations(sets, params, fluid, state), expect_pairs);
        return fluid;
    };
    params.simd = SimdChoice::scalar_loops();
    const FluidState scalar = evaluate(false);
    double largest = 0.0;
    for (size_t i = 0; i < scalar.size(); ++i)
        largest = std::max(largest, std::sqrt(double(scalar.ax[i]) * scalar.ax[i] +
                                              double(scalar.ay[i]) * scalar.ay[i] +
                                              double(scalar.az[i]) * scalar.az[i]));
    ASSERT_GT(largest, 1.0);  // m/s^2: the ball and the box stir the water
    for (int64_t target : simd_targets()) {
        const std::string name = simd_target_name(target);
        SCOPED_TRACE(name);
        params.simd = SimdChoice::on_target(target);
        const FluidState simd = evaluate(true);
        std::printf("  %s: non-pressure accelerations from the pairs within %.2e of %.3g m/s^2\n",
                    name.c_str(), max_relative_vector(simd, scalar), largest);
        EXPECT_LT(max_relative_vector(simd, scalar), kTolerance);
    }
    // Surface tension needs the colour field, which the pairs do not give: the grid pass.
    params.simd = SimdChoice::best();
    params.surface_tension = 0.0728f;
    FluidState fluid = world.fluid();
    DfsphState state;
    compute_density_and_factor(sets, params, fluid, state);
    EXPECT_FALSE(compute_non_pressure_accelerations(sets, params, fluid, state));
}

// DFSPH sums the density in the pass that gathers its pairs: on every path it must be the
// density summation's result (compute_density), the neighbour counts exactly. On the scalar
// path both sum each particle's neighbours in the same order: to the bit. The SIMD density
// summation visits each fluid pair once and adds its share to both particles, so its sums run
// in another order: float rounding of about 30 terms, within 1e-6 of rho.
TEST(Simd, DfsphDensityIsTheDensitySummationOnEveryPath) {
    const Simulation world = moving_world(KernelPair::Cubic);
    const NeighbourSets sets = world.neighbour_sets();
    std::vector<std::string> paths = {"scalar"};
    for (int64_t target : simd_targets()) paths.push_back(simd_target_name(target));
    for (const std::string& path : paths) {
        SCOPED_TRACE(path);
        FluidParams params = world.params();
        params.simd = parse_simd_choice(path).value();
        FluidState summed = world.fluid(), gathered = world.fluid();
        compute_density(sets, params, summed);
        DfsphState state;
        compute_density_and_factor(sets, params, gathered, state);
        ASSERT_EQ(gathered.size(), summed.size());
        const float tolerance = path == "scalar" ? 0.0f : 1e-6f;
        size_t differing = 0;
        for (size_t i = 0; i < summed.size(); ++i)
            differing +=
                std::abs(gathered.density[i] - summed.density[i]) > tolerance * summed.density[i] ||
                gathered.neighbours[i] != summed.neighbours[i];
        EXPECT_EQ(differing, 0u);
        std::printf("  %s: density within %.1e of the summation\n", path.c_str(),
                    max_relative(gathered.density, summed.density));
        EXPECT_GT(state.pairs.pairs(), 20 * summed.size());  // about 28 fluid pairs each
    }
}

// The force pass replays the density pass's walk of the fluid pairs (PairVisitLog) when both
// run over the same particles: on every target the same accelerations to the bit as its own
// walk gives, the log's bytes all read (a debug build asserts it per column); not over a copy
// of the particles, nor with surface tension's other groups; and the world's log lapses when
// its particles move, until its next density pass.
TEST(Simd, ForcePassReplaysTheDensityPassWalk) {
    for (const float tension : {0.0f, 0.0728f}) {
        SCOPED_TRACE(tension);
        const Simulation world = moving_world(KernelPair::Cubic, "small_bodies.json", 60, tension);
        FluidParams params = world.params();
        for (int64_t target : simd_targets()) {
            const std::string name = simd_target_name(target);
            SCOPED_TRACE(name);
            params.simd = SimdChoice::on_target(target);
            FluidState fluid = world.fluid();
            BoundaryParticles walls = world.boundary();
            BoundaryParticles bodies = world.bodies().particles().particles;
            PairVisitLog log;
            NeighbourSets sets = world.neighbour_sets();
            sets.visit_log = &log;
            compute_fluid_and_wall_density(sets, params, fluid, walls, &world.wall_share(),
                                           &bodies);
            compute_pressure(params, fluid.density, fluid.pressure);
            ASSERT_TRUE(log.valid);
            size_t bytes = 0;
            for (const PairVisitLog::Column& c : log.columns) bytes += c.used;
            EXPECT_GT(bytes, fluid.size());  // a byte per candidate vector, several per group
            // Over a copy of the particles the log is not replayed.
            FluidState copy = fluid;
            compute_accelerations(sets, params, copy);
            EXPECT_EQ(log.replays, 0u);
            compute_accelerations(sets, params, fluid);
            EXPECT_EQ(log.replays, tension > 0.0f ? 0u : 1u);
            NeighbourSets own_walk = sets;
            own_walk.visit_log = nullptr;
            FluidState walked = fluid;
            compute_accelerations(own_walk, params, walked);
            EXPECT_EQ(fluid.ax, walked.ax);
            EXPECT_EQ(fluid.ay, walked.ay);
            EXPECT_EQ(fluid.az, walked.az);
            EXPECT_EQ(copy.ax, walked.ax);
        }
    }
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_dam.json");
    Simulation world(def);
    world.refresh();
    EXPECT_TRUE(world.visit_log().valid);
    world.step();
    EXPECT_FALSE(world.visit_log().valid);  // the step moved the particles
    world.refresh();
    EXPECT_TRUE(world.visit_log().valid);
}

// Pressure coupling's force on each body particle: the SIMD force pass takes it from the same
// pair terms that the particle adds to its fluid neighbours (their opposite, times m); the
// scalar reference sums it in a pass of its own (body_particle_forces). They agree within
// 1e-5 of the largest force, on every target, with no-slip bodies, with and without surface
// tension (a world in motion: the ball and the crate in the water); the scalar path leaves
// the arrays unfilled.
TEST(Simd, BodyParticleForcesFromTheForcePassAreTheScalarSums) {
    for (const float tension : {0.0f, 0.0728f}) {
        SCOPED_TRACE(tension);
        const Simulation world = moving_world(KernelPair::Cubic, "small_bodies.json", 60, tension);
        const NeighbourSets sets = world.neighbour_sets();
        ParticleFloats fx, fy, fz;
        body_particle_forces(sets, world.params(), world.fluid(), fx, fy, fz);
        const size_t n = fx.size();
        ASSERT_GT(n, 40u);
        double scale = 0.0;
        size_t pushed = 0;
        for (size_t i = 0; i < n; ++i) {
            const double f =
                std::sqrt(double(fx[i]) * fx[i] + double(fy[i]) * fy[i] + double(fz[i]) * fz[i]);
            scale = std::max(scale, f);
            pushed += f > 0.0;
        }
        ASSERT_GT(pushed, n / 10) << "the bodies are in the water";
        ParticleFloats gx(n, 7.0f), gy(n, 7.0f), gz(n, 7.0f);
        BodyParticleForces onto{gx.data(), gy.data(), gz.data(), true};
        FluidState fluid = world.fluid();
        FluidParams params = world.params();
        params.simd = SimdChoice::scalar_loops();
        compute_accelerations(sets, params, fluid, true, &onto);
        EXPECT_FALSE(onto.filled);
        for (int64_t target : simd_targets()) {
            SCOPED_TRACE(simd_target_name(target));
            params.simd = SimdChoice::on_target(target);
            std::fill(gx.begin(), gx.end(), 7.0f);
            onto.filled = false;
            fluid = world.fluid();
            compute_accelerations(sets, params, fluid, true, &onto);
            ASSERT_TRUE(onto.filled);
            double worst = 0.0;
            for (size_t i = 0; i < n; ++i) {
                const double dx = double(gx[i]) - fx[i], dy = double(gy[i]) - fy[i],
                             dz = double(gz[i]) - fz[i];
                worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
            }
            EXPECT_LT(worst / scale, kTolerance) << "largest force " << scale << " N";
        }
    }
}

// CSF's passes (colour gradient, normals, curvature, force) and Akinci's (colour gradient,
// cohesion, curvature, adhesion to the walls and a body) on every target agree with the
// scalar loops on the same state: the same band, the same particles with a normal, the
// normals within 1e-5 and the accelerations within kTolerance of the field's largest.
TEST(Simd, SurfaceTensionPassesAgreeWithScalarOnEveryTarget) {
    for (const SurfaceTensionModel model :
         {SurfaceTensionModel::Csf, SurfaceTensionModel::Akinci2013}) {
        const bool csf = model == SurfaceTensionModel::Csf;
        SCOPED_TRACE(kSurfaceTensionModelNames[size_t(model)]);
        WorldDef def = load_scene(BUOY_SOURCE_DIR "/tests/scenes/small_bodies.json");
        def.solver.surface_tension_model = model;
        def.solver.surface_tension = csf ? 0.0728f : 1.0f;  // sigma [N/m], or gamma
        def.solver.adhesion = csf ? 0.0f : 1.0f;
        if (!csf) def.bodies.at(0).adhesion = 3.0f;
        Simulation world(def, scalar_options());
        for (int i = 0; i < 60; ++i) world.step();
        world.refresh();
        const NeighbourSets sets = world.neighbour_sets();
        ParticleFloats body_adhesion;
        for (const BodyDef& body : def.bodies)
            body_adhesion.push_back(body.adhesion.value_or(def.solver.adhesion));
        auto surface_forces = [&](const SimdChoice& simd, SurfaceNormals& normals) {
            FluidParams params = world.params();
            params.simd = simd;
            FluidState fluid = world.fluid();
            for (auto* a : {&fluid.ax, &fluid.ay, &fluid.az}) std::fill(a->begin(), a->end(), 0.0f);
            if (csf) {
                compute_surface_normals(sets, params, fluid, normals);
                add_csf_accelerations(sets, params, normals, fluid);
            } else {
                compute_colour_gradients(sets, params, fluid, normals);
                add_akinci_accelerations(sets, params, body_adhesion, normals, fluid);
            }
            return fluid;
        };
        SurfaceNormals scalar_normals;
        const FluidState scalar = surface_forces(SimdChoice::scalar_loops(), scalar_normals);
        auto has_normal = [](const SurfaceNormals& s, size_t i) {
            return s.nx[i] != 0.0f || s.ny[i] != 0.0f || s.nz[i] != 0.0f;
        };
        size_t normals = 0;  // Akinci's model has none
        for (size_t i = 0; csf && i < scalar.size(); ++i) normals += has_normal(scalar_normals, i);
        if (csf) {
            ASSERT_GT(normals, scalar.size() / 10) << "a surface with normals";
        }
        for (int64_t target : simd_targets()) {
            SCOPED_TRACE(simd_target_name(target));
            SurfaceNormals simd_normals;
            const FluidState simd = surface_forces(SimdChoice::on_target(target), simd_normals);
            EXPECT_LT(max_relative_field(simd_normals.gx, scalar_normals.gx), kTolerance);
            EXPECT_LT(
                max_relative_field(simd_normals.colour_gradient, scalar_normals.colour_gradient),
                kTolerance);
            if (csf) {
                EXPECT_EQ(simd_normals.band, scalar_normals.band);
                double worst_normal = 0.0;
                size_t either = 0;
                for (size_t i = 0; i < scalar.size(); ++i) {
                    either += has_normal(scalar_normals, i) != has_normal(simd_normals, i);
                    worst_normal = std::max(
                        {worst_normal, std::abs(double(simd_normals.nx[i]) - scalar_normals.nx[i]),
                         std::abs(double(simd_normals.ny[i]) - scalar_normals.ny[i]),
                         std::abs(double(simd_normals.nz[i]) - scalar_normals.nz[i])});
                }
                EXPECT_EQ(either, 0u) << "particles with a normal on one path only";
                EXPECT_LT(worst_normal, 1e-5);
                std::printf(
                    "%s: %zu of %zu particles with a normal, largest normal difference %.2g\n",
                    simd_target_name(target).c_str(), normals, scalar.size(), worst_normal);
            }
            const double error = max_relative_vector(simd, scalar);
            EXPECT_LT(error, kTolerance);
            std::printf("%s: accelerations %.2g of the largest\n", simd_target_name(target).c_str(),
                        error);
        }
    }
}

TEST(Simd, ChoicesAndNames) {
    ASSERT_TRUE(parse_simd_choice("scalar"));
    EXPECT_EQ(parse_simd_choice("scalar")->name(), "scalar");
    EXPECT_TRUE(parse_simd_choice("scalar")->scalar);
    ASSERT_TRUE(parse_simd_choice("auto"));
    EXPECT_EQ(parse_simd_choice("auto")->name(), simd_target_name(simd_targets().front()));
    EXPECT_EQ(*parse_simd_choice("auto"), SimdChoice::best());
    EXPECT_FALSE(parse_simd_choice("avx9000"));
    EXPECT_NE(simd_choices().find("scalar, auto"), std::string::npos);
    // Every target has its own entry in the dispatch tables, and it runs that target's code.
    std::vector<size_t> entries;
    for (int64_t target : simd_targets()) {
        const SimdChoice choice = *parse_simd_choice(simd_target_name(target));
        EXPECT_EQ(choice.target, target);
        EXPECT_EQ(simd_dispatched_target(choice), target) << simd_target_name(target);
        entries.push_back(choice.dispatch_index);
    }
    std::sort(entries.begin(), entries.end());
    EXPECT_EQ(std::unique(entries.begin(), entries.end()), entries.end());
}

}  // namespace
}  // namespace buoy
