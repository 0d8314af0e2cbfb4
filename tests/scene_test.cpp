// Scene files: defaults, and one-line errors naming the file, the key path and the value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "buoy/scene.hpp"
#include "scene/scene_loader.hpp"
#include "sim/scene_limits.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

const char* kMinimal = R"({"container": {"min": [0,0,0], "max": [1,1,0.5]},
                           "fluid": [{"box": {"min": [0,0,0], "max": [0.3,0.6,0.5]}}]})";

std::string error_of(const std::string& text) {
    try {
        parse_scene(text, "bad.json");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

// Replaces the first occurrence of `from` in the minimal scene.
std::string minimal_with(const std::string& from, const std::string& to) {
    std::string s = kMinimal;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
}

// A ball's keys, open for more of them.
constexpr const char* kBall =
    "{\"shape\": \"sphere\", \"radius\": 0.05, \"density\": 500, \"position\": [0.6, 0.5, "
    "0.25], ";

// The minimal scene with a "solver" object of these keys.
std::string with_solver(const std::string& keys) {
    return minimal_with("\"container\"", "\"solver\": {" + keys + "}, \"container\"");
}

TEST(Scene, DefaultsMatchTheDocumentation) {
    const WorldDef w = parse_scene(kMinimal, "ok.json");
    EXPECT_EQ(w.solver.method, "wcsph");
    EXPECT_FLOAT_EQ(w.solver.particle_spacing, 0.02f);
    EXPECT_FLOAT_EQ(w.solver.support_factor, 2.0f);
    EXPECT_FLOAT_EQ(w.solver.rest_density, 1000.0f);
    EXPECT_FLOAT_EQ(w.solver.gravity.y, -9.81f);
    EXPECT_FLOAT_EQ(w.solver.viscosity, 0.01f);
    EXPECT_EQ(w.solver.kernel, KernelPair::Cubic);
    EXPECT_EQ(w.solver.time_step_mode, TimeStepMode::Cfl);
    EXPECT_FLOAT_EQ(w.solver.cfl, 0.4f);
    EXPECT_FLOAT_EQ(w.solver.time_step_max, 0.001f);
    EXPECT_TRUE(w.container.open_top);
    EXPECT_EQ(w.container.slip, Slip::Free);
    EXPECT_DOUBLE_EQ(w.output.fps, 30.0);
    EXPECT_TRUE(w.output.particles);
    EXPECT_TRUE(w.output.checkpoint);
    EXPECT_FALSE(w.solver.speed_of_sound.has_value());
    EXPECT_EQ(w.solver.density, DensityMethod::Summation);
    EXPECT_FALSE(w.solver.density_diffusion.on());
}

// Diffusion alone asks for the continuity density; an object takes the model and delta.
TEST(Scene, DensityDiffusionKeys) {
    const WorldDef plain = parse_scene(with_solver("\"density_diffusion\": 0.05"), "ok.json");
    EXPECT_EQ(plain.solver.density, DensityMethod::Continuity);
    EXPECT_FLOAT_EQ(plain.solver.density_diffusion.delta, 0.05f);
    EXPECT_EQ(plain.solver.density_diffusion.model, DensityDiffusionModel::Fourtakas2019);
    const WorldDef object =
        parse_scene(with_solver("\"density_diffusion\": {\"model\": \"molteni2009\"}"), "ok.json");
    EXPECT_EQ(object.solver.density_diffusion.model, DensityDiffusionModel::Molteni2009);
    EXPECT_FLOAT_EQ(object.solver.density_diffusion.delta, kDefaultDiffusionDelta);
    const WorldDef undiffused = parse_scene(with_solver("\"density\": \"continuity\""), "ok.json");
    EXPECT_TRUE(undiffused.solver.carries_density());
    EXPECT_FALSE(undiffused.solver.density_diffusion.on());
}

TEST(Scene, ArtificialViscosityKeys) {
    const WorldDef number = parse_scene(with_solver("\"artificial_viscosity\": 0.03"), "ok.json");
    EXPECT_FLOAT_EQ(number.solver.artificial_viscosity, 0.03f);
    EXPECT_FALSE(number.solver.viscosity_switch);
    const WorldDef constant = parse_scene(
        with_solver("\"artificial_viscosity\": {\"model\": \"constant\", \"alpha\": 0.04}"),
        "ok.json");
    EXPECT_FLOAT_EQ(constant.solver.artificial_viscosity, 0.04f);
    EXPECT_FALSE(constant.solver.viscosity_switch);
    const WorldDef defaults = parse_scene(
        with_solver("\"artificial_viscosity\": {\"model\": \"morris_monaghan1997\"}"), "ok.json");
    ASSERT_TRUE(defaults.solver.viscosity_switch);
    // docs/scene-format.md's defaults.
    EXPECT_FLOAT_EQ(defaults.solver.viscosity_switch->alpha_max, 0.1f);
    EXPECT_FLOAT_EQ(defaults.solver.viscosity_switch->alpha_min, 0.0f);
    EXPECT_FLOAT_EQ(defaults.solver.viscosity_switch->decay, 0.02f);
    const WorldDef set = parse_scene(
        with_solver("\"artificial_viscosity\": {\"alpha_min\": 0.01, \"alpha_max\": 0.3, "
                    "\"decay\": 0.1}"),
        "ok.json");
    ASSERT_TRUE(set.solver.viscosity_switch);  // the object's default model is the switch
    EXPECT_FLOAT_EQ(set.solver.viscosity_switch->alpha_min, 0.01f);
    EXPECT_FLOAT_EQ(set.solver.viscosity_switch->alpha_max, 0.3f);
    EXPECT_FLOAT_EQ(set.solver.viscosity_switch->decay, 0.1f);
}

TEST(Scene, SurfaceTensionKeys) {
    const WorldDef number = parse_scene(with_solver("\"surface_tension\": 0.07"), "ok.json");
    EXPECT_EQ(number.solver.surface_tension_model, SurfaceTensionModel::Muller2003);
    EXPECT_FLOAT_EQ(number.solver.surface_tension, 0.07f);
    EXPECT_EQ(number.solver.density, DensityMethod::Summation);
    const WorldDef csf =
        parse_scene(with_solver("\"surface_tension\": {\"sigma\": 0.0728}"), "ok.json");
    EXPECT_EQ(csf.solver.surface_tension_model, SurfaceTensionModel::Csf);
    EXPECT_FLOAT_EQ(csf.solver.surface_tension, 0.0728f);
    EXPECT_EQ(csf.solver.density, DensityMethod::Continuity);  // CSF's default under WCSPH
    const WorldDef summed = parse_scene(
        with_solver("\"density\": \"summation\", \"surface_tension\": {\"sigma\": 0.07}"),
        "ok.json");
    EXPECT_EQ(summed.solver.density, DensityMethod::Summation);
    const WorldDef dfsph = parse_scene(
        with_solver("\"method\": \"dfsph\", \"surface_tension\": {\"sigma\": 0.07}"), "ok.json");
    EXPECT_EQ(dfsph.solver.density, DensityMethod::Summation);
    const WorldDef muller =
        parse_scene(with_solver("\"surface_tension\": {\"model\": \"muller2003\", \"sigma\": 0.07, "
                                "\"surface_threshold\": 40}"),
                    "ok.json");
    EXPECT_EQ(muller.solver.surface_tension_model, SurfaceTensionModel::Muller2003);
    EXPECT_FLOAT_EQ(muller.solver.surface_threshold, 40.0f);
    EXPECT_EQ(muller.solver.density, DensityMethod::Summation);
    const WorldDef akinci =
        parse_scene(with_solver("\"surface_tension\": {\"model\": \"akinci2013\", \"gamma\": 2, "
                                "\"adhesion\": 0.5}"),
                    "ok.json");
    EXPECT_EQ(akinci.solver.surface_tension_model, SurfaceTensionModel::Akinci2013);
    EXPECT_FLOAT_EQ(akinci.solver.surface_tension, 2.0f);
    EXPECT_FLOAT_EQ(akinci.solver.adhesion, 0.5f);
    EXPECT_EQ(akinci.solver.density, DensityMethod::Summation);
    // A body's own beta, or the walls' where it sets none.
    const WorldDef adhesive = parse_scene(
        minimal_with("\"container\"",
                     "\"solver\": {\"surface_tension\": {\"model\": "
                     "\"akinci2013\", \"adhesion\": 0.5}}, \"bodies\": [" +
                         std::string(kBall) + "\"adhesion\": 2}, " + std::string(kBall) +
                         "\"name\": \"other\"}], "
                         "\"container\""),
        "ok.json");
    ASSERT_EQ(adhesive.bodies.size(), 2u);
    EXPECT_FLOAT_EQ(adhesive.bodies[0].adhesion.value_or(-1.0f), 2.0f);
    EXPECT_FALSE(adhesive.bodies[1].adhesion.has_value());
    // CSF's continuity density gives way to the summed one beside bodies under impulse
    // coupling (which shares the bodies' density into the sum).
    const WorldDef impulse =
        parse_scene(minimal_with("\"container\"",
                                 "\"solver\": {\"surface_tension\": {\"sigma\": 0.07}}, "
                                 "\"coupling\": {\"method\": \"impulse\"}, \"bodies\": [" +
                                     std::string(kBall) + "\"name\": \"b\"}], \"container\""),
                    "ok.json");
    EXPECT_EQ(impulse.solver.density, DensityMethod::Summation);
}

TEST(Scene, TheExampleOfTheIssueParses) {
    const std::string text = R"({
      "solver": {"method": "wcsph", "particle_spacing": 0.02, "support_factor": 2.0,
                 "rest_density": 1000, "gravity": [0, -9.81, 0], "viscosity": 0.01,
                 "surface_tension": 0.0, "speed_of_sound": 20,
                 "time_step": {"mode": "cfl", "cfl": 0.4, "max": 0.001}},
      "container": {"min": [0, 0, 0], "max": [1, 1, 0.5], "open_top": true, "slip": "free"},
      "fluid":     [{"box": {"min": [0, 0, 0], "max": [0.3, 0.6, 0.5]}}],
      "emitters":  [{"position": [0.5, 0.9, 0.25], "direction": [0, -1, 0], "radius": 0.05, "speed": 1.0, "max_particles": 5000}],
      "obstacles": [{"box": {"min": [0.6, 0, 0.2], "max": [0.7, 0.1, 0.3]}}],
      "probes":    [{"name": "H1", "type": "height", "position": [0.5, 0.25]},
                    {"name": "P1", "type": "pressure", "position": [0.999, 0.05, 0.25]}],
      "output":    {"fps": 30, "particles": "vtk"}
    })";
    const WorldDef w = parse_scene(text, "example.json");
    EXPECT_EQ(w.emitters.size(), 1u);
    EXPECT_EQ(w.probes.size(), 2u);
    EXPECT_EQ(w.probes[0].type, ProbeType::Height);
    EXPECT_FLOAT_EQ(w.probes[0].position.z, 0.25f);
    EXPECT_FLOAT_EQ(*w.solver.speed_of_sound, 20.0f);
}

struct BadCase {
    std::string text;
    std::string expected;  // substring of the message
};

TEST(Scene, BadInputNamesFileKeyAndValue) {
    const BadCase cases[] = {
        {"{\"container\": {\"min\": [0,0,0],\n \"max\": [1,1,1]", "bad.json:2:"},  // malformed
        {with_solver("\"particle_spacing\": -0.02"),
         "bad.json: solver.particle_spacing: must be > 0 (got -0.02)"},
        {with_solver("\"particle_spacing\": 0"), "solver.particle_spacing: must be > 0 (got 0)"},
        {with_solver("\"viscosty\": 0.1"), "solver.viscosty: unknown key"},
        {minimal_with("\"container\"", "\"colour\": 3, \"container\""),
         "bad.json: colour: unknown key"},
        {with_solver("\"rest_density\": \"water\""),
         "solver.rest_density: must be a number (got \"water\")"},
        {minimal_with("[0.3,0.6,0.5]", "[1.3,0.6,0.5]"),
         "fluid[0].box: block lies (partly) outside the container"},
        {minimal_with("[0.3,0.6,0.5]", "[0.3,0.6]"),
         "fluid[0].box.max: must be an array of 3 numbers"},
        {minimal_with("{\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}}", "{}"),
         "fluid[0]: give a fluid block one of \"box\", \"sphere\" or \"ellipsoid\""},
        {minimal_with("{\"box\"",
                      "{\"sphere\": {\"centre\": [0.5, 0.5, 0.2], \"radius\": 0.1}, \"box\""),
         "fluid[0]: give a fluid block one of \"box\", \"sphere\" or \"ellipsoid\""},
        {minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                      "\"sphere\": {\"centre\": [0.5, 0.5, 0.2], \"radius\": 0.005}"),
         "fluid[0].sphere.radius: must be at least half the particle spacing (0.010000 m)"},
        {minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                      "\"sphere\": {\"centre\": [0.5, 0.5, 0.2], \"radius\": 0.3}"),
         "fluid[0].sphere: block lies (partly) outside the container"},
        {minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                      "\"ellipsoid\": {\"centre\": [0.5, 0.5, 0.2], \"radii\": [0.1, 0, 0.1]}"),
         "fluid[0].ellipsoid.radii: must be at least half the particle spacing"},
        {minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                      "\"sphere\": {\"center\": [0.5, 0.5, 0.2], \"radius\": 0.1}"),
         "fluid[0].sphere.center: unknown key"},
        {with_solver("\"time_step\": {\"mode\": \"rk4\"}"),
         "solver.time_step.mode: must be \"cfl\" or \"fixed\" (got \"rk4\")"},
        {with_solver("\"kernel\": \"gauss\""), "solver.kernel: must be"},
        {with_solver("\"surface_tension\": {\"model\": \"akinci\", \"sigma\": 0.07}"),
         "solver.surface_tension.model: must be \"csf\", \"akinci2013\" or \"muller2003\" (got "
         "\"akinci\")"},
        {with_solver("\"surface_tension\": {\"sigma\": 0.07, \"adhesion\": 1}"),
         "solver.surface_tension.adhesion: is Akinci's (model \"akinci2013\") only"},
        {with_solver("\"surface_tension\": {\"model\": \"akinci2013\", \"sigma\": 0.07}"),
         "solver.surface_tension.sigma: akinci2013 takes \"gamma\""},
        {with_solver("\"surface_tension\": {\"model\": \"akinci2013\", \"gamma\": -1}"),
         "solver.surface_tension.gamma: must be >= 0 (got -1)"},
        {with_solver("\"surface_tension\": {\"model\": \"csf\"}"),
         "solver.surface_tension.sigma: is required"},
        {with_solver("\"surface_tension\": {\"sigma\": -1}"),
         "solver.surface_tension.sigma: must be >= 0 (got -1)"},
        {with_solver("\"surface_tension\": {\"sigma\": 0.07, \"surface_threshold\": 5}"),
         "solver.surface_tension.surface_threshold: is Müller's (model \"muller2003\") only"},
        {with_solver("\"surface_tension\": {\"sigma\": 0.07}, \"surface_threshold\": 5"),
         "solver.surface_threshold: goes inside the surface_tension object"},
        {minimal_with("\"fluid\"",
                      "\"bodies\": [" + std::string(kBall) + "\"adhesion\": 1}], \"fluid\""),
         "bodies[0].adhesion: body \"body0\": is Akinci's: set solver.surface_tension.model to "
         "\"akinci2013\""},
        {minimal_with("\"container\"",
                      "\"solver\": {\"surface_tension\": {\"model\": "
                      "\"akinci2013\", \"gamma\": 1}}, \"bodies\": [" +
                          std::string(kBall) + "\"adhesion\": -1}], \"container\""),
         "bodies[0].adhesion: body \"body0\": must be >= 0"},
        {with_solver("\"surface_tension\": {\"sigma\": 0.07, \"gamma\": 1}"),
         "solver.surface_tension.gamma: is Akinci's (model \"akinci2013\") only"},
        {with_solver("\"artificial_viscosity\": 1.5"),
         "solver.artificial_viscosity: must be between 0 and 1 (got 1.5)"},
        {with_solver("\"artificial_viscosity\": {\"model\": \"balsara\"}"),
         "solver.artificial_viscosity.model: must be \"morris_monaghan1997\" or \"constant\" "
         "(got \"balsara\")"},
        {with_solver("\"artificial_viscosity\": {\"model\": \"constant\"}"),
         "solver.artificial_viscosity.alpha: is required"},
        {with_solver("\"artificial_viscosity\": {\"model\": \"constant\", \"alpha\": 0.1, "
                     "\"decay\": 0.1}"),
         "solver.artificial_viscosity.decay: is the switch's (model \"morris_monaghan1997\") only"},
        {with_solver("\"artificial_viscosity\": {\"alpha\": 0.1}"),
         "solver.artificial_viscosity.alpha: is the constant model's; the switch takes alpha_min "
         "and alpha_max"},
        {with_solver("\"artificial_viscosity\": {\"alpha_min\": 0.2, \"alpha_max\": 0.1}"),
         "solver.artificial_viscosity.alpha_min: must be between 0 and alpha_max (got 0.2)"},
        {with_solver("\"artificial_viscosity\": {\"alpha_max\": -1}"),
         "solver.artificial_viscosity.alpha_max: must be between 0 and 1 (got -1)"},
        {with_solver("\"artificial_viscosity\": {\"decay\": 0}"),
         "solver.artificial_viscosity.decay: must be between 0.01 and 10 (got 0)"},
        {with_solver("\"method\": \"dfsph\", \"artificial_viscosity\": {}"),
         "solver.artificial_viscosity: model \"morris_monaghan1997\" is WCSPH's (not yet DFSPH's)"},
        {with_solver("\"density\": \"continuity\", \"artificial_viscosity\": {}"),
         "solver.artificial_viscosity: model \"morris_monaghan1997\" works with solver.density "
         "\"summation\""},
        {with_solver("\"density\": \"sph\""),
         "solver.density: must be \"summation\" or \"continuity\" (got \"sph\")"},
        {with_solver("\"density_diffusion\": 2"),
         "solver.density_diffusion: must be between 0 and 1 (delta), or an object (got 2)"},
        {with_solver("\"density_diffusion\": {\"model\": \"antuono\"}"),
         "solver.density_diffusion.model: must be \"fourtakas2019\" or \"molteni2009\""},
        {with_solver("\"density\": \"summation\", \"density_diffusion\": 0.1"),
         "solver.density_diffusion: diffuses the continuity density"},
        {with_solver("\"method\": \"dfsph\", \"density_diffusion\": 0.1"),
         "solver.density_diffusion: the continuity density and its diffusion are WCSPH's"},
        {minimal_with("\"fluid\"",
                      "\"probes\": [{\"name\": \"a\", \"type\": \"height\", \"position\": [0.5, "
                      "0.1, 0.2]}], \"fluid\""),
         "probes[0].position: a height probe takes [x, z]"},
        {minimal_with("\"fluid\"",
                      "\"emitters\": [{\"position\": [0.5, 0.5, 0.2], \"speed\": -1}], \"fluid\""),
         "emitters[0].speed: must be > 0 (got -1)"},
        {"[1, 2]", "bad.json: (top level): must be an object"},
        {minimal_with("\"container\"", "\"parallel\": {\"partition\": \"hsfc\"}, \"container\""),
         "bad.json: parallel.partition: must be \"rcb\""},
        {minimal_with("\"container\"",
                      "\"parallel\": {\"rebalance_imbalance\": 0.9}, \"container\""),
         "bad.json: parallel.rebalance_imbalance: must be between 1 and 100 (got 0.9)"},
        {minimal_with("\"container\"", "\"parallel\": {\"rebalance_interval\": 0}, \"container\""),
         "bad.json: parallel.rebalance_interval: must be a whole number of steps"},
        // A frame per picosecond: frames with no step between them, without end.
        {minimal_with("\"container\"", "\"output\": {\"fps\": 1e12}, \"container\""),
         "bad.json: output.fps: must be at most 10000 frames per simulated second (got "
         "1000000000000.0)"},
        // Beyond float range: would be infinity in the solver.
        {with_solver("\"viscosity\": 3.5e38"),
         "solver.viscosity: must be finite (at most 3.4e38 in size) (got 3.5e+38)"},
        {minimal_with("[0.3,0.6,0.5]", "[0.3,0.6,3.5e38]"),
         "fluid[0].box.max: must be an array of 3 finite numbers"},
        {minimal_with("\"fluid\"",
                      "\"emitters\": [{\"position\": [0.5, 0.5, 0.2], \"max_particles\": "
                      "10000000000000000000}], \"fluid\""),
         "emitters[0].max_particles: is too large (got 10000000000000000000)"},
        {R"({"container": {"min": [0,0,0], "max": [1,1,1]}})",
         "the scene has neither fluid nor bodies"},
        // Beyond double's range: the JSON library's out_of_range, not a parse_error (it
        // ended the program before; found by tests/fuzz/scene_fuzzer.cpp).
        {"{\"container\": {\"min\": [0,0,0],\n \"max\": [1,1,1e400]}}",
         "bad.json:2:14: malformed JSON: number overflow parsing '1e400'"},
        // Found by tests/fuzz/world_fuzzer.cpp: an infinite support radius; a nozzle whose
        // disc of particles would never finish sampling.
        {with_solver("\"particle_spacing\": 3.4e38"),
         "solver.particle_spacing: must be at most 1000 m (got 3.4e+38)"},
        {minimal_with("\"fluid\"",
                      "\"emitters\": [{\"position\": [0.5, 0.5, 0.2], \"radius\": 3.4e38}], "
                      "\"fluid\""),
         "emitters[0].radius: must be at most the container's largest side (1 m) (got 3.4e+38)"},
        // A shaken tank (container.motion).
        {minimal_with("[1,1,0.5]}", "[1,1,0.5], \"motion\": {\"frequency\": 1}}"),
         "container.motion.amplitude: is required"},
        {minimal_with("[1,1,0.5]}", "[1,1,0.5], \"motion\": {\"amplitude\": 0.01}}"),
         "container.motion.frequency: is required"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": -0.01, \"frequency\": 1}}"),
         "container.motion.amplitude: must be >= 0 (got -0.01)"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": 0.01, \"frequency\": 0}}"),
         "container.motion.frequency: must be > 0 (got 0)"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": 0.01, "
                      "\"frequency\": 1, \"axis\": [0, 0, 0]}}"),
         "container.motion.axis: must not be the zero vector"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": 0.01, "
                      "\"frequency\": 1, \"cycles\": 1.3}}"),
         "container.motion.cycles: must be a positive multiple of 0.5 (the tank ends at rest) "
         "(got 1.3)"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": 1, \"frequency\": 100}}"),
         "container.motion.frequency: with amplitude 1 m gives a peak acceleration of 394784 "
         "m/s^2; at most 1e4 m/s^2 (about 1000 g) (got 100)"},
        {minimal_with("[1,1,0.5]}",
                      "[1,1,0.5], \"motion\": {\"amplitude\": 0.01, "
                      "\"frequency\": 1, \"phase\": 1}}"),
         "container.motion.phase: unknown key"},
    };
    for (const auto& c : cases) {
        const std::string msg = error_of(c.text);
        EXPECT_NE(msg.find(c.expected), std::string::npos)
            << "message: " << msg << "\nexpected: " << c.expected;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    }
}

// A ball of fluid: the lattice points within the radius, centred on the centre.
TEST(Scene, ASphereOfFluidFillsItsBall) {
    const WorldDef def =
        parse_scene(minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                                 "\"sphere\": {\"centre\": [0.5, 0.5, 0.25], \"radius\": 0.2}"),
                    "ball.json");
    ASSERT_EQ(def.fluid.size(), 1u);
    const Simulation w(def);
    const FluidState& f = w.fluid();
    const double s = def.solver.particle_spacing, r = 0.2;
    const double ball = 4.0 / 3.0 * 3.14159265358979 * r * r * r / (s * s * s);
    EXPECT_NEAR(double(f.size()), ball, 0.02 * ball);  // the volume, within 2 %
    double cx = 0, cy = 0, cz = 0, farthest = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        cx += f.x[i], cy += f.y[i], cz += f.z[i];
        const double dx = f.x[i] - 0.5, dy = f.y[i] - 0.5, dz = f.z[i] - 0.25;
        farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    const double n = double(f.size());
    EXPECT_NEAR(cx / n, 0.5, 1e-5);  // symmetric about its centre
    EXPECT_NEAR(cy / n, 0.5, 1e-5);
    EXPECT_NEAR(cz / n, 0.25, 1e-5);
    EXPECT_LE(farthest, r + 1e-6);
    EXPECT_GT(farthest, r - s);
}

// An ellipsoid: its volume, and its reach along each axis its radius.
TEST(Scene, AnEllipsoidOfFluidFillsItsVolume) {
    const WorldDef def = parse_scene(
        minimal_with("\"box\": {\"min\": [0,0,0], \"max\": [0.3,0.6,0.5]}",
                     "\"ellipsoid\": {\"centre\": [0.5, 0.5, 0.25], \"radii\": [0.3, 0.2, 0.15]}"),
        "ellipsoid.json");
    const Simulation w(def);
    const FluidState& f = w.fluid();
    const double s = def.solver.particle_spacing;
    const double volume = 4.0 / 3.0 * 3.14159265358979 * 0.3 * 0.2 * 0.15 / (s * s * s);
    EXPECT_NEAR(double(f.size()), volume, 0.02 * volume);
    const double radii[3] = {0.3, 0.2, 0.15}, centre[3] = {0.5, 0.5, 0.25};
    const ParticleFloats* axes[3] = {&f.x, &f.y, &f.z};
    for (int a = 0; a < 3; ++a) {
        const auto [lo, hi] = std::minmax_element(axes[a]->begin(), axes[a]->end());
        EXPECT_NEAR(*hi - centre[a], radii[a], s) << "axis " << a;
        EXPECT_NEAR(centre[a] - *lo, radii[a], s) << "axis " << a;
    }
}

TEST(Scene, EveryShippedSceneLoadsAndBuilds) {
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(BUOY_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        SCOPED_TRACE(entry.path().string());
        const WorldDef def = load_scene(entry.path().string());
        const Simulation world(def, testing::test_options());
        EXPECT_GT(world.fluid().size() + world.bodies().size(), 0u);
        ++scenes;
    }
    EXPECT_GE(scenes, 5);
}

TEST(Scene, MissingFileIsAnError) {
    try {
        load_scene("/nonexistent/scene.json");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json: cannot open"),
                  std::string::npos);
    }
}

// The message of the SceneError that building the world throws, or "" when it builds.
// The world's refusal of a scene (under a memory budget, when given), or "" when it builds.
std::string world_error_of(const WorldDef& def, std::optional<double> budget = std::nullopt) {
    ExecutionOptions options = testing::test_options();
    options.memory_budget_bytes = budget;
    try {
        Simulation world(def, options);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

std::string world_error_of(const std::string& text) {
    return world_error_of(parse_scene(text, "bad.json"));
}

// Scenes that pass the loader's checks key by key but hold numbers beyond float's range
// once combined (found by tests/fuzz/world_fuzzer.cpp; the first two were undefined
// float-to-int conversions, the third a NaN run).
TEST(Scene, WorldsBeyondFloatRangeAreRefusedWithTheirKey) {
    // A container of 1e38 m: the grid's cell counts do not fit an int (the wall particles'
    // count is what the message then names).
    EXPECT_NE(world_error_of(minimal_with("[1,1,0.5]", "[1,3.4e38,0.5]"))
                  .find("solver.particle_spacing: 0.02 gives 5.37e+42 particles, beyond the 2e9"),
              std::string::npos);
    // A spacing of 1e-8 m in a container of 1e-6 m: few particles, but 1/h^9 is infinite.
    const std::string tiny =
        R"({"solver": {"particle_spacing": 1e-8},
            "container": {"min": [0,0,0], "max": [1e-6,1e-6,1e-6]},
            "fluid": [{"box": {"min": [0,0,0], "max": [5e-7,5e-7,5e-7]}}]})";
    EXPECT_NE(world_error_of(tiny).find("bad.json: solver.particle_spacing: 1e-08 (with "
                                        "solver.rest_density 1000) gives a support radius of "
                                        "2e-08 m"),
              std::string::npos)
        << world_error_of(tiny);
    // A rest density of 1e-45 kg/m^3 (float's smallest): the particle mass is 0.
    EXPECT_NE(world_error_of(with_solver("\"rest_density\": 1e-45"))
                  .find("particle mass of 0 kg, beyond float's range"),
              std::string::npos);
    // A nozzle pointing along [1e38, 0, 0] is a nozzle pointing along x: its squared length
    // is taken in double, and it builds.
    EXPECT_EQ(world_error_of(minimal_with(
                  "\"fluid\"",
                  "\"emitters\": [{\"position\": [0.5, 0.5, 0.2], \"direction\": [3e38, 0, 0]}], "
                  "\"fluid\"")),
              "");
}

TEST(Scene, TooManyParticlesForMemoryIsRefusedBeforeAllocating) {
    const WorldDef w = parse_scene(with_solver("\"particle_spacing\": 0.0001"), "huge.json");
    try {
        Simulation world(w, testing::test_options());
        FAIL() << "built a world of " << world.fluid().size() << " particles";
    } catch (const SceneError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("huge.json: solver.particle_spacing: "), std::string::npos) << msg;
        EXPECT_NE(msg.find("particles"), std::string::npos) << msg;
    }
}

// Arrays and objects nested 10,000 and 1,000,000 levels deep, as the whole file and inside
// bodies, fluid and solver, are refused before they are parsed, naming the file, the line and
// column and the limit; no recursion runs once per level (dumping such a value for a message
// used to overflow the stack).
TEST(Scene, DeepNestingIsRefusedWithItsPlace) {
    for (const size_t levels : {size_t(10000), size_t(1000000)}) {
        for (const char* open : {"[", "{\"a\": "}) {
            const std::string close = open[0] == '[' ? "]" : "}";
            std::string deep;
            for (size_t i = 0; i < levels; ++i) deep += open;
            deep += "1";
            for (size_t i = 0; i < levels; ++i) deep += close;
            const std::string ok = R"("container": {"min": [0, 0, 0], "max": [1, 1, 1]})";
            for (const std::string& text :
                 {deep, "{" + ok + ", \"bodies\": [" + deep + "]}",
                  "{" + ok + ", \"fluid\": " + deep + "}",
                  "{" + ok + ", \"solver\": {\"gravity\": " + deep + "}}"}) {
                SCOPED_TRACE(text.substr(0, 60));
                try {
                    parse_scene(text, "deep.json");
                    FAIL() << "accepted " << levels << " levels";
                } catch (const SceneError& e) {
                    const std::string msg = e.what();
                    EXPECT_EQ(msg.rfind("deep.json:1:", 0), 0u) << msg;
                    EXPECT_NE(msg.find("nested deeper than 256 levels"), std::string::npos) << msg;
                }
            }
        }
    }
    // 256 levels are within the limit (then refused for what they are, not their depth), and
    // brackets inside strings do not count.
    std::string at_limit(255, '[');
    at_limit += std::string(255, ']');
    try {
        parse_scene("{\"fluid\": " + at_limit + "}", "limit.json");
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()).find("nested deeper"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(parse_scene(R"({"name": ")" + std::string(1000, '[') + R"(\"{", )" +
                                    R"("container": {"min": [0, 0, 0], "max": [1, 1, 1]},
                                    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}]})",
                                "strings.json"));
}

// A nozzle's budget beyond what the build can index is refused by its own key, and a budget
// too large for the memory is blamed on it too, not on the spacing.
TEST(Scene, ANozzlesBudgetIsBlamedByItsKey) {
    const std::string tank = R"("container": {"min": [0, 0, 0], "max": [1, 1, 1]})";
    try {
        parse_scene("{" + tank + R"(, "emitters": [{"position": [0.5, 0.9, 0.5],
                    "max_particles": 1000000000000}]})",
                    "nozzle.json");
        FAIL() << "a budget of 1e12 particles was accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("nozzle.json: emitters[0].max_particles: is more "
                                             "than the 2e9 particles this build supports "
                                             "(got 1000000000000)"),
                  std::string::npos)
            << e.what();
    }
    const WorldDef big = parse_scene("{" + tank + R"(, "emitters": [{"position": [0.5, 0.9, 0.5],
                    "max_particles": 10}, {"position": [0.2, 0.9, 0.5],
                    "max_particles": 1500000000}]})",
                                     "nozzle.json");
    const std::string refused = world_error_of(big, 1.0e9);  // 1.5e9 particles in 1 GB
    EXPECT_NE(refused.find("nozzle.json: emitters[1].max_particles: 1500000000"), std::string::npos)
        << refused;
}

// A scene too large for the memory budget is refused before it allocates, blamed on the
// part that needs most (here its bodies' surface samples, then its probes), with what it
// needs and the budget.
TEST(Scene, BodiesAndProbesCountInTheMemoryBudget) {
    std::string bodies;
    for (int k = 0; k < 8; ++k) {
        char body[200];
        std::snprintf(body, sizeof body,
                      R"(%s{"name": "b%d", "shape": "sphere", "radius": 0.12, "density": 500,
                         "position": [%g, %g, %g]})",
                      k ? ", " : "", k, 0.125 + 0.25 * (k & 1), 0.125 + 0.25 * ((k >> 1) & 1),
                      0.125 + 0.25 * (k >> 2));
        bodies += body;
    }
    const WorldDef crowded = parse_scene(R"({"solver": {"particle_spacing": 0.01},
        "container": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}, "bodies": [)" +
                                             bodies + "]}",
                                         "crowded.json");
    // Eight bodies of 5,000 samples each in 2 MB.
    const std::string crowded_refused = world_error_of(crowded, 2.0e6);
    EXPECT_NE(
        crowded_refused.find("crowded.json: bodies[0]: body \"b0\" (8 bodies' surface samples"),
        std::string::npos)
        << crowded_refused;
    EXPECT_NE(crowded_refused.find("more than the memory budget of 1.9 MiB"), std::string::npos)
        << crowded_refused;
    std::string probes;
    for (int k = 0; k < 5000; ++k)
        probes += (k ? ", " : "") + std::string(R"({"name": "p)") + std::to_string(k) +
                  R"(", "type": "pressure", "position": [0.5, 0.1, 0.5]})";
    const WorldDef probed = parse_scene(R"({"solver": {"particle_spacing": 0.05},
        "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}], "probes": [)" +
                                            probes + "]}",
                                        "probed.json");
    const std::string probed_refused = world_error_of(probed, 1.0e6);  // 5,000 probes in 1 MB
    EXPECT_NE(probed_refused.find("probed.json: probes: 5000 probes: the scene needs"),
              std::string::npos)
        << probed_refused;
    // With room for them, it is built.
    EXPECT_EQ(world_error_of(probed, 1.0e8), "");
}

// A world split over processes weighs one process's share against its budget (the fluid and
// the grid's cells divided among them, with a halo and the rebalancing's slack; the walls
// whole): a scene too large for one process's budget fits one of eight.
TEST(Scene, SplitWorldsWeighAProcesssShare) {
    EXPECT_EQ(split_share(1.0e6, 1), 1.0);
    // The halo the share allows for, against the one measured at 1,005,536 particles
    // (docs/parallel.md, "Speed and the halo"), within 25 %.
    for (const auto& [parts, measured] : {std::pair{2, 0.075}, {4, 0.161}, {8, 0.334}}) {
        const double halo = split_share(1.005536e6, size_t(parts)) * parts / 1.1 - 1.0;
        EXPECT_NEAR(halo, measured, 0.25 * measured) << parts << " processes";
    }
    EXPECT_EQ(split_share(100.0, 64), 1.0);  // tiny parts: at most the whole
    const WorldDef big = parse_scene(R"({"solver": {"particle_spacing": 0.01},
        "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "fluid": [{"box": {"min": [0, 0, 0], "max": [1, 1, 0.5]}}]})",
                                     "big.json");
    const GridGeometry grid = GridGeometry::covering(glm::vec3(-0.06f), glm::vec3(1.06f), 0.02f, 2);
    auto fits = [&](double budget, size_t parts) {
        try {
            check_scene_size(big, grid, 3, budget, parts);
        } catch (const SceneError&) {
            return false;
        }
        return true;
    };
    // The least budget each fits, to 0.1 %.
    auto least_budget = [&](size_t parts) {
        double lo = 1.0, hi = 1.0e12;
        while (hi > 1.001 * lo) {
            const double mid = std::sqrt(lo * hi);
            (fits(mid, parts) ? hi : lo) = mid;
        }
        return hi;
    };
    const double one = least_budget(1), eight = least_budget(8);
    std::printf("500,000 particles: one process needs %.3g bytes, one of 8 processes %.3g\n", one,
                eight);
    EXPECT_GT(one, 100.0 * 5.0e5);  // over 100 bytes a particle
    EXPECT_LT(eight, 0.5 * one);
    EXPECT_GT(eight, split_share(5.0e5, 8) * one);  // the walls whole
    std::string refused;
    try {
        check_scene_size(big, grid, 3, 0.9 * eight, 8);
    } catch (const SceneError& e) {
        refused = e.what();
    }
    EXPECT_NE(refused.find("big.json: solver.particle_spacing: 0.01: the scene needs"),
              std::string::npos)
        << refused;
    EXPECT_NE(refused.find("one of 8 processes about"), std::string::npos) << refused;
    EXPECT_NE(refused.find("more than a process's memory budget of"), std::string::npos) << refused;
}

}  // namespace
}  // namespace buoy
