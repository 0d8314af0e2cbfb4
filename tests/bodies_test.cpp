// Rigid bodies: Bullet's motion without fluid, momentum exchange with the fluid, the
// bodies' scene keys and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "bodies/impulse_coupling.hpp"
#include "buoy/mesh_shape.hpp"
#include "buoy/scene.hpp"
#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"
#include "validation_support.hpp"

namespace buoy {
namespace {

Simulation world_from(const std::string& json) {
    return Simulation(parse_scene(json, "bodies-test"), testing::test_options());
}

void run_until(Simulation& world, double t) {
    while (world.time() < t - 1e-12) world.step(t - world.time());
}

TEST(Bodies, FreeFallMatchesHalfGTSquared) {
    // No fluid; fixed dt 0.5 ms. Symplectic Euler falls g dt^2 n(n + 1) / 2 after n steps:
    // 1/2 g t^2 (1 + dt / t), 0.06 % long at t = 0.8 s.
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.05, "time_step": {"mode": "fixed", "fixed": 0.0005}},
      "container": {"min": [0, 0, 0], "max": [1, 5, 1]},
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.05, "density": 800,
                  "position": [0.5, 4.5, 0.5]},
                 {"name": "crate", "shape": "box", "size": [0.1, 0.2, 0.1], "density": 300,
                  "position": [0.25, 4.0, 0.25]}]
    })");
    ASSERT_EQ(w.bodies().size(), 2u);
    EXPECT_EQ(w.fluid().size(), 0u);
    const double t = 0.8;
    run_until(w, t);
    const double expected = 0.5 * 9.81 * t * t;
    for (size_t k = 0; k < 2; ++k) {
        const double start = w.def().bodies[k].position.y;
        const double fallen = start - w.bodies().state(k).position.y;
        std::printf("free fall %s: %.6f m, 1/2 g t^2 = %.6f m (%+.3f %%)\n",
                    w.bodies().def(k).name.c_str(), fallen, expected,
                    100 * (fallen / expected - 1));
        EXPECT_NEAR(fallen, expected, 0.001 * expected);
        EXPECT_NEAR(w.bodies().state(k).velocity.y, -9.81 * t, 0.001 * 9.81 * t);
        EXPECT_FLOAT_EQ(w.bodies().state(k).position.x, w.def().bodies[k].position.x);
    }
}

TEST(Bodies, ABodyRestingOnTheFloorStaysPut) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.05},
      "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.1, "density": 800,
                  "position": [0.3, 0.1, 0.5]},
                 {"name": "crate", "shape": "box", "size": [0.2, 0.1, 0.2], "density": 600,
                  "position": [0.7, 0.05, 0.5]}]
    })");
    run_until(w, 1.0);
    for (size_t k = 0; k < 2; ++k) {
        const BodyState& s = w.bodies().state(k);
        const glm::vec3 moved = s.position - w.def().bodies[k].position;
        EXPECT_LT(std::sqrt(glm::dot(moved, moved)), 1e-3) << w.bodies().def(k).name;
        EXPECT_LT(std::sqrt(glm::dot(s.velocity, s.velocity)), 1e-2) << w.bodies().def(k).name;
    }
}

TEST(Bodies, AHeldBodyWaitsAndThenFalls) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.05, "time_step": {"mode": "fixed", "fixed": 0.0005}},
      "container": {"min": [0, 0, 0], "max": [1, 2, 1]},
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.05, "density": 800,
                  "position": [0.5, 1.5, 0.5], "hold_until": 0.2}]
    })");
    run_until(w, 0.2);
    EXPECT_FLOAT_EQ(w.bodies().state(0).position.y, 1.5f);
    run_until(w, 0.5);
    EXPECT_NEAR(1.5 - w.bodies().state(0).position.y, 0.5 * 9.81 * 0.3 * 0.3, 0.005);
}

using testing::total_momentum;

// A blob of fluid shot at a ball, gravity off, far from the walls: the ball takes momentum
// and the total is conserved.
void check_momentum_exchange(const std::string& method, double tolerance) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "gravity": [0, 0, 0], "speed_of_sound": 20},
      "container": {"min": [0, 0, 0], "max": [2, 2, 2]},
      "fluid": [{"box": {"min": [0.56, 0.9, 0.9], "max": [0.76, 1.1, 1.1]},
                 "velocity": [1.5, 0, 0]}],
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.08, "density": 500,
                  "position": [1.0, 1.02, 1.01]}],
      "coupling": {"method": ")" +
                              method + R"("}
    })");
    ASSERT_EQ(w.fluid().size(), 1000u);
    const glm::dvec3 p0 = total_momentum(w);
    const double scale = std::sqrt(glm::dot(p0, p0));
    double worst = 0.0;
    for (double t = 0.02; t <= 0.3 + 1e-9; t += 0.02) {
        run_until(w, t);
        const glm::dvec3 d = total_momentum(w) - p0;
        worst = std::max(worst, std::sqrt(glm::dot(d, d)) / scale);
    }
    const double ball = w.bodies().mass(0) * double(w.bodies().state(0).velocity.x);
    std::printf("%s coupling: ball took %.1f %% of the momentum; worst drift %.2e relative\n",
                method.c_str(), 100 * ball / scale, worst);
    EXPECT_GT(ball, 0.05 * scale);  // the blob did hit the ball
    EXPECT_LT(worst, tolerance);
    EXPECT_EQ(w.stats().particles_lost, 0);
}

TEST(Bodies, ImpulseCouplingConservesMomentum) {
    check_momentum_exchange("impulse", 1e-4);
}
TEST(Bodies, PressureCouplingConservesMomentum) {
    check_momentum_exchange("pressure", 1e-4);
}

// A ball thrown into shallow water at 4 m/s (faster than it reaches when dropped from the
// scenes' heights) and onto the floor: no fluid particle gets into it as far as its outer
// layer of boundary particles (half a spacing under the surface; a particle squeezed against
// the floor may touch the surface), and the ball does not pass through the floor.
void check_no_tunnelling(const std::string& method) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "speed_of_sound": 40, "artificial_viscosity": 0.05},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.12, 0.4]}}],
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.06, "density": 900,
                  "position": [0.2, 0.2, 0.2], "velocity": [0, -4, 0]}],
      "coupling": {"method": ")" +
                              method + R"("}
    })");
    const float r = w.def().bodies[0].radius;
    const float layer = r - 0.5f * w.params().spacing;
    size_t worst_inside = 0;
    float lowest = 1.0f, min_distance = 1.0f;
    for (double t = 0.005; t <= 0.1 + 1e-9; t += 0.005) {  // on the floor by 0.035 s
        run_until(w, t);
        const FluidState& f = w.fluid();
        const glm::vec3 c = w.bodies().state(0).position;
        size_t inside = 0;
        for (size_t i = 0; i < f.size(); ++i) {
            const float d = glm::length(glm::vec3(f.x[i], f.y[i], f.z[i]) - c);
            min_distance = std::min(min_distance, d);
            inside += d < layer;
        }
        worst_inside = std::max(worst_inside, inside);
        lowest = std::min(lowest, c.y);
    }
    std::printf(
        "%s coupling: closest fluid particle %.4f m from the centre (radius %.3f), "
        "lowest centre %.4f m\n",
        method.c_str(), min_distance, r, lowest);
    EXPECT_EQ(worst_inside, 0u);
    EXPECT_GT(lowest, r - 0.002f);  // on the floor at worst
}

TEST(Bodies, AFastBallDoesNotTunnelPressureCoupling) {
    check_no_tunnelling("pressure");
}
TEST(Bodies, AFastBallDoesNotTunnelImpulseCoupling) {
    check_no_tunnelling("impulse");
}

TEST(Bodies, AFixedBodyStaysAndTheFluidFlowsAroundIt) {
    // The blob of the momentum tests hits a fixed ball: the ball does not move, and the
    // fluid loses forward momentum to it without entering it.
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "gravity": [0, 0, 0], "speed_of_sound": 20},
      "container": {"min": [0, 0, 0], "max": [2, 2, 2]},
      "fluid": [{"box": {"min": [0.56, 0.9, 0.9], "max": [0.76, 1.1, 1.1]},
                 "velocity": [1.5, 0, 0]}],
      "bodies": [{"name": "post", "shape": "sphere", "radius": 0.08, "density": 500,
                  "position": [1.0, 1.02, 1.01], "dynamic": false}]
    })");
    const glm::dvec3 p0 = total_momentum(w);
    run_until(w, 0.3);
    const BodyState& s = w.bodies().state(0);
    EXPECT_EQ(s.position, w.def().bodies[0].position);
    EXPECT_EQ(s.velocity, glm::vec3(0.0f));
    EXPECT_LT(total_momentum(w).x, 0.9 * p0.x);  // it did hit the ball
    const FluidState& f = w.fluid();
    for (size_t i = 0; i < f.size(); ++i)
        ASSERT_GT(glm::length(glm::vec3(f.x[i], f.y[i], f.z[i]) - s.position),
                  0.08f - 0.5f * 0.02f);
}

// Impulse coupling: a fluid particle against a body counts the body's share of its density
// (body_density_share.hpp). Without it the layer next to a body misses about 15 % of rest
// density (the lattice's part beyond a flat face, 150 kg/m^3 half a spacing from it) and
// reads as a free surface. Fluid on the lattice round a box whose faces lie on the lattice's
// cell faces, as fluid does against a wall: the layer against a face, away from the box's
// edges and the walls, must sum to rest density.
TEST(Bodies, FluidAgainstABodyHasItsRestDensityImpulseCoupling) {
    Simulation w = world_from(R"({
      "solver": {"particle_spacing": 0.02, "gravity": [0, 0, 0]},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]}}],
      "bodies": [{"name": "b", "shape": "box", "size": [0.2, 0.2, 0.2], "density": 500,
                  "position": [0.2, 0.2, 0.2], "dynamic": false}],
      "coupling": {"method": "impulse"}
    })");
    w.refresh();
    const FluidState& f = w.fluid();
    const float s = 0.02f, half = 0.1f;
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const glm::vec3 q = glm::abs(glm::vec3(f.x[i], f.y[i], f.z[i]) - glm::vec3(0.2f));
        // Half a spacing off one face, at least a support radius (2 s) from its edges.
        int on_face = 0, inside_face = 0;
        for (int a = 0; a < 3; ++a) {
            on_face += int(std::abs(q[a] - half - 0.5f * s) < 0.1f * s);
            inside_face += int(q[a] < half - 2.0f * s);
        }
        if (on_face != 1 || inside_face != 2) continue;
        const double error = f.density[i] / 1000.0 - 1.0;
        sum += error, worst = std::max(worst, std::abs(error)), ++n;
    }
    std::printf(
        "%d particles against the box's faces: density error mean %+.4f %%, worst %.4f %%\n", n,
        100 * sum / n, 100 * worst);
    // 36 on each face whose layer was created: a lattice point exactly half a spacing off a
    // face is kept or not with the rounding of its coordinates (3 of the 6 faces here).
    ASSERT_GE(n, 36);
    EXPECT_EQ(n % 36, 0);
    EXPECT_LT(worst, 0.001);
}

TEST(Bodies, FluidIsNotCreatedInsideABody) {
    Simulation w = world_from(R"({
      "container": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
      "fluid": [{"box": {"min": [0, 0, 0], "max": [0.4, 0.2, 0.4]}}],
      "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.1, "density": 500,
                  "position": [0.2, 0.2, 0.2]}]
    })");
    const FluidState& f = w.fluid();
    EXPECT_LT(f.size(), 20u * 10u * 20u);
    for (size_t i = 0; i < f.size(); ++i)
        EXPECT_FALSE(w.def().bodies[0].contains({f.x[i], f.y[i], f.z[i]})) << i;
    // And the pressure-coupled ball carries boundary particles in two shells.
    EXPECT_GT(w.bodies().sampled_particles(), 200u);
}

TEST(MeshBodies, AnObjBoxHasTheBoxsVolumeCentreAndInertia) {
    std::string error;
    const auto mesh = load_obj_mesh(BUOY_SOURCE_DIR "/tests/data/box_150x75x150.obj", 1.0f, error);
    ASSERT_TRUE(mesh) << error;
    const double a = 0.15, b = 0.075, c = 0.15;
    EXPECT_NEAR(mesh->volume, a * b * c, 1e-5 * a * b * c);  // float vertices
    EXPECT_NEAR(mesh->obj_centre.x, 1.075, 1e-5);
    EXPECT_NEAR(mesh->obj_centre.y, 2.0375, 1e-5);
    EXPECT_NEAR(mesh->obj_centre.z, 3.075, 1e-5);
    // Unit density: I_xx = V (b^2 + c^2) / 12, no products of inertia.
    const double v = a * b * c;
    EXPECT_NEAR(mesh->unit_inertia[0][0], v * (b * b + c * c) / 12,
                1e-4 * v * (b * b + c * c) / 12);
    EXPECT_NEAR(mesh->unit_inertia[1][1], v * (a * a + c * c) / 12,
                1e-4 * v * (a * a + c * c) / 12);
    EXPECT_NEAR(mesh->unit_inertia[2][2], v * (a * a + b * b) / 12,
                1e-4 * v * (a * a + b * b) / 12);
    EXPECT_NEAR(mesh->unit_inertia[1][0], 0.0, 1e-9);
    // Inside, outside, and the distance to the nearest face.
    glm::vec3 normal;
    EXPECT_NEAR(mesh->signed_distance({0.0f, 0.0f, 0.0f}, normal), -0.0375, 1e-6);
    EXPECT_NEAR(normal.y * normal.y, 1.0, 1e-6);
    EXPECT_NEAR(mesh->signed_distance({0.0f, 0.1f, 0.0f}, normal), 0.1 - 0.0375, 1e-6);
    EXPECT_NEAR(normal.y, 1.0, 1e-6);
    // Scaled: volume by the cube of the scale.
    const auto big = load_obj_mesh(BUOY_SOURCE_DIR "/tests/data/box_150x75x150.obj", 2.0f, error);
    ASSERT_TRUE(big);
    EXPECT_NEAR(big->volume, 8 * a * b * c, 1e-5 * a * b * c);
}

TEST(MeshBodies, InsideOutAndOpenMeshes) {
    std::vector<glm::vec3> v;
    for (int k = 0; k < 8; ++k) v.push_back(glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    // The unit cube's 12 triangles, wound inward.
    std::vector<uint32_t> inward = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                                    2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
    std::string error;
    const auto flipped = make_mesh_shape(v, inward, error);
    ASSERT_TRUE(flipped) << error;
    EXPECT_NEAR(flipped->volume, 1.0, 1e-6);
    EXPECT_NEAR(flipped->winding_number({0.0f, 0.0f, 0.0f}), 1.0, 1e-4);
    EXPECT_NEAR(flipped->winding_number({2.0f, 0.0f, 0.0f}), 0.0, 1e-4);
    // A flat sheet encloses nothing.
    std::vector<glm::vec3> flat = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}};
    EXPECT_FALSE(make_mesh_shape(flat, {0, 1, 2, 1, 3, 2, 0, 2, 1, 1, 2, 3}, error));
    EXPECT_NE(error.find("not a closed surface"), std::string::npos) << error;
    // The cube with one face's two triangles missing is open; with one triangle wound the
    // other way, its volume and inside test would be wrong: both refused, naming an edge.
    std::vector<uint32_t> open(inward.begin(), inward.end() - 6);
    EXPECT_FALSE(make_mesh_shape(v, open, error));
    EXPECT_NE(error.find("has a face on one side only"), std::string::npos) << error;
    std::vector<uint32_t> twisted = inward;
    std::swap(twisted[1], twisted[2]);
    EXPECT_FALSE(make_mesh_shape(v, twisted, error));
    EXPECT_NE(error.find("the faces beside it are wound against each other"), std::string::npos)
        << error;
    // A vertex that is not a number.
    std::vector<glm::vec3> bad = v;
    bad[5].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(make_mesh_shape(bad, inward, error));
    EXPECT_NE(error.find("not a finite number (vertex 6)"), std::string::npos) << error;
    // Each triangle with corners of its own, as some exporters write them (the positions are
    // welded for the check), plus a triangle of no area: the same closed cube.
    std::vector<glm::vec3> split;
    std::vector<uint32_t> own;
    for (uint32_t k : inward) own.push_back(uint32_t(split.size())), split.push_back(v[k]);
    own.insert(own.end(), {0, 0, 1});
    const auto welded = make_mesh_shape(split, own, error);
    ASSERT_TRUE(welded) << error;
    EXPECT_NEAR(welded->volume, 1.0, 1e-6);
}

void check_mesh_box_like_box(const std::string& method) {
    // The same box as a primitive and as an OBJ mesh, let go in still water: the same
    // boundary lattice, so the same fluid force and motion (to float rounding). Placed off
    // the fluid lattice, so that no fluid point lies exactly half a spacing from a face
    // (where float rounding would decide whether it is created). The speed compared is the
    // mean over the last 50 ms: under impulse coupling the instantaneous one jumps with each
    // step's contacts, by 3 % between float roundings of the same primitive box (-0.1743,
    // -0.1771 and -0.1794 m/s at 0.25 s for three orders of the same sums), more than the
    // 2 % this test allows for the mesh's own rounding.
    struct Motion {
        BodyState end;
        double mean_vy;
        size_t sampled;
    };
    auto run = [&](const std::string& shape) {
        Simulation w = world_from(R"({
          "solver": {"particle_spacing": 0.025, "speed_of_sound": 20, "viscosity": 0.05},
          "container": {"min": [0, 0, 0], "max": [0.3, 0.3, 0.3]},
          "fluid": [{"box": {"min": [0, 0, 0], "max": [0.3, 0.15, 0.3]}}],
          "bodies": [{"name": "box", )" +
                                  shape + R"(, "density": 600,
                      "position": [0.153, 0.165, 0.153], "hold_until": 0.05}],
          "coupling": {"method": ")" +
                                  method + R"("}
        })");
        run_until(w, 0.2);
        const double y0 = w.bodies().state(0).position.y;
        run_until(w, 0.25);
        const BodyState end = w.bodies().state(0);
        return Motion{end, (double(end.position.y) - y0) / 0.05, w.bodies().sampled_particles()};
    };
    const Motion primitive = run(R"("shape": "box", "size": [0.15, 0.075, 0.15])");
    const Motion mesh =
        run(R"("shape": "mesh", "mesh": ")" BUOY_SOURCE_DIR R"(/tests/data/box_150x75x150.obj")");
    std::printf(
        "%s coupling: primitive box y %.5f m, mean vy %.4f m/s; mesh box y %.5f m, "
        "mean vy %.4f m/s\n",
        method.c_str(), primitive.end.position.y, primitive.mean_vy, mesh.end.position.y,
        mesh.mean_vy);
    EXPECT_EQ(primitive.sampled, mesh.sampled);            // (none for impulse coupling)
    EXPECT_LT(primitive.end.position.y, 0.165f - 0.005f);  // it did move (down into the water)
    EXPECT_LT(primitive.mean_vy, -0.05);                   // and still sinks
    EXPECT_NEAR(mesh.end.position.y, primitive.end.position.y, 1e-4);
    EXPECT_NEAR(mesh.mean_vy, primitive.mean_vy, 0.02 * std::abs(primitive.mean_vy) + 1e-4);
}

TEST(MeshBodies, AMeshBoxFloatsLikeTheSameBoxPressureCoupling) {
    check_mesh_box_like_box("pressure");
}
TEST(MeshBodies, AMeshBoxFloatsLikeTheSameBoxImpulseCoupling) {
    check_mesh_box_like_box("impulse");
}

TEST(MeshBodies, ATiltedMeshBoxFallsFlatOnTheFloor) {
    // The OBJ box is tilted 30 degrees in its own file, so its principal axes are not the
    // file's axes; dropped on the floor it tips over and lies on its largest face.
    Simulation w =
        world_from(R"({
      "solver": {"particle_spacing": 0.05},
      "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "bodies": [{"name": "slab", "shape": "mesh", "mesh": ")" BUOY_SOURCE_DIR
                   R"(/tests/data/tilted_box.obj", "density": 500, "position": [0.5, 0.3, 0.5]}]
    })");
    run_until(w, 2.0);
    const BodyState& s = w.bodies().state(0);
    // Lowest vertex on the floor, centre half the thinnest edge above it, at rest.
    float lowest = 1e9f;
    for (const glm::vec3& v : w.bodies().def(0).mesh->vertices)
        lowest = std::min(lowest, (s.position + s.orientation * v).y);
    EXPECT_NEAR(lowest, 0.0, 0.003);
    EXPECT_NEAR(s.position.y, 0.025, 0.003);
    EXPECT_LT(std::sqrt(glm::dot(s.velocity, s.velocity)), 0.01);
}

std::string scene_error(const std::string& bodies, const std::string& extra = "") {
    try {
        parse_scene(R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1], "open_top": false},
                        "bodies": )" +
                        bodies + extra + "}",
                    "bodies.json");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "no error";
}

TEST(Bodies, BadBodiesNameTheBodyAndTheKey) {
    const std::pair<std::string, std::string> cases[] = {
        {R"([{"name": "b", "shape": "cone", "radius": 0.1, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies.json: bodies[0].shape: body \"b\": must be \"sphere\", \"box\" or \"mesh\" (got "
         "\"cone\")"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].radius: body \"b\": must be > 0 (got 0)"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "density": -5, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].density: body \"b\": must be > 0 (got -5)"},
        {R"([{"name": "b", "shape": "box", "size": [0.1, 0, 0.1], "mass": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].size: body \"b\": every edge must be > 0"},
        {R"([{"name": "b", "shape": "box", "size": [0.1, 0.1, 0.1], "mass": 0, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].mass: body \"b\": must be > 0 (got 0)"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "density": 1, "position": [0.95, 0.5, 0.5]}])",
         "bodies[0].position: body \"b\": the body lies (partly) outside the container"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].density: body \"b\": give exactly one of \"density\" and \"mass\""},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "density": 1, "position": [0.5, 0.5, 0.5]},
             {"name": "b", "shape": "sphere", "radius": 0.1, "density": 1, "position": [0.2, 0.5, 0.5]}])",
         "bodies[1].name: is used by another body"},
        {R"([{"name": "duck", "shape": "mesh", "mesh": "no/such/duck.obj", "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].mesh: body \"duck\": cannot read OBJ file 'no/such/duck.obj'"},
        {R"([{"name": "b", "shape": "sphere", "mesh": "x.obj", "radius": 0.1, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].mesh: body \"b\": only a \"mesh\" body takes it"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "density": 1, "position": [0.5, 0.5, 0.5], "colour": 1}])",
         "bodies[0].colour: unknown key"},
        // Thinner than two particle spacings (the default 0.02 m): the fluid cannot see it.
        {R"([{"name": "b", "shape": "sphere", "radius": 0.019, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].radius: body \"b\": is 0.038 m across at its thinnest, less than 2 particle "
         "spacings (0.04 m): the fluid cannot resolve it (got 0.019)"},
        {R"([{"name": "b", "shape": "box", "size": [0.3, 0.03, 0.3], "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].size: body \"b\": is 0.03 m across at its thinnest"},
        {R"([{"name": "b", "shape": "mesh", "mesh": ")" BUOY_SOURCE_DIR
         R"(/tests/data/box_150x75x150.obj", "scale": 0.1, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "bodies[0].scale: body \"b\": is 0.0075 m across at its thinnest"},
        {R"([{"name": "b", "shape": "sphere", "radius": 0.1, "density": 1, "position": [0.5, 0.5, 0.5]}])",
         "coupling.method: must be \"pressure\" or \"impulse\" (got \"glue\")"},
    };
    for (size_t c = 0; c < std::size(cases); ++c) {
        const std::string extra =
            c + 1 == std::size(cases) ? R"(, "coupling": {"method": "glue"})" : "";
        const std::string msg = scene_error(cases[c].first, extra);
        EXPECT_NE(msg.find(cases[c].second), std::string::npos)
            << "message: " << msg << "\nexpected: " << cases[c].second;
    }
}

}  // namespace
}  // namespace buoy
