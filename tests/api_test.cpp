// The public C++ API (include/buoy/): scenes from a file, a JSON string or code; a World's
// options, stepping and advancing; the arrays viewed in place; bodies, probes, statistics;
// the writers and checkpoints. Only the public headers are included, as a user's program
// would (the layer check keeps them free of the internals).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <buoy/buoy.hpp>

namespace {

const std::string kDam = BUOY_SOURCE_DIR "/tests/scenes/small_dam.json";
const std::string kBodies = BUOY_SOURCE_DIR "/tests/scenes/small_bodies.json";

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::filesystem::path fresh_folder(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("buoy_api_test_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

template <class T>
std::vector<T> copy(std::span<const T> s) {
    return {s.begin(), s.end()};
}

// A scene built in code: a block of water in a tank, nothing read from a file.
buoy::WorldDef scene_in_code() {
    buoy::WorldDef def;
    def.source = "in code";
    def.solver.particle_spacing = 0.02f;
    def.solver.speed_of_sound = 20.0f;
    def.container.box = {{0.0f, 0.0f, 0.0f}, {0.3f, 0.3f, 0.2f}};
    def.fluid.push_back({{{0.0f, 0.0f, 0.0f}, {0.1f, 0.2f, 0.2f}}, glm::vec3(0.0f)});
    def.probes.push_back({"h", buoy::ProbeType::Height, {0.02f, 0.0f, 0.1f}});
    return def;
}

TEST(PublicApi, ScenesFromAFileAStringAndCodeBuildWorlds) {
    const buoy::WorldDef from_file = buoy::load_scene(kDam);
    const buoy::WorldDef from_text = buoy::parse_scene(read_text(kDam), "small_dam.json");
    EXPECT_EQ(buoy::World(from_file).size(), buoy::World(from_text).size());
    buoy::World coded(scene_in_code());
    EXPECT_EQ(coded.size(), 5u * 10u * 10u);  // 0.1 x 0.2 x 0.2 m at 0.02 m
    EXPECT_GT(coded.wall_particles(), 0u);
    EXPECT_GT(coded.particle_mass(), 0.0f);
    try {
        buoy::parse_scene(R"({"solver": {"particle_spacing": -1}})", "bad.json");
        FAIL() << "a negative spacing was accepted";
    } catch (const buoy::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("solver.particle_spacing"), std::string::npos);
    }
}

TEST(PublicApi, OptionsAreCheckedAndKept) {
    buoy::WorldOptions bad;
    bad.simd = "avx9000";
    try {
        buoy::World w(scene_in_code(), bad);
        FAIL() << "an unknown SIMD path was accepted";
    } catch (const buoy::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("WorldOptions.simd: 'avx9000'"), std::string::npos)
            << e.what();
    }
    const std::vector<std::string> paths = buoy::simd_paths();
    ASSERT_GE(paths.size(), 3u);
    EXPECT_EQ(paths[0], "scalar");
    EXPECT_EQ(paths[1], "auto");
    buoy::WorldOptions options;
    options.threads = 1;
    options.simd = "scalar";
    buoy::World w(scene_in_code(), options);
    EXPECT_EQ(w.simd(), "scalar");
    EXPECT_EQ(w.options().threads, 1);
    buoy::WorldOptions best;
    EXPECT_EQ(buoy::World(scene_in_code(), best).simd(), paths[2]);  // auto: the best target
    EXPECT_GT(buoy::available_memory_bytes(), 1e6);
}

// A world made as one part of a split (WorldOptions::part, parts) holds only its share of the
// fluid, every particle in exactly one part; alone it refuses to step; bad parts are refused.
TEST(PublicApi, APartOfASplitWorldHoldsItsShareAndStepsOnlySplit) {
    const size_t whole = buoy::World(scene_in_code()).size();
    std::vector<uint32_t> ids;
    for (int part = 0; part < 3; ++part) {
        buoy::WorldOptions options;
        options.part = part, options.parts = 3;
        buoy::World w(scene_in_code(), options);
        EXPECT_GT(w.size(), whole / 6) << "part " << part;
        EXPECT_LT(w.size(), whole / 2) << "part " << part;
        ids.insert(ids.end(), w.ids().begin(), w.ids().end());
        try {
            w.step();
            FAIL() << "part " << part << " stepped alone";
        } catch (const buoy::SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("a world made as part " + std::to_string(part) +
                                                 " of 3"),
                      std::string::npos)
                << e.what();
        }
    }
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids.size(), whole);
    EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end());  // each once
    for (const auto& [part, parts] : {std::pair{3, 3}, {-1, 2}, {0, 0}}) {
        buoy::WorldOptions bad;
        bad.part = part, bad.parts = parts;
        try {
            buoy::World w(scene_in_code(), bad);
            FAIL() << "part " << part << " of " << parts << " was accepted";
        } catch (const buoy::SceneError& e) {
            EXPECT_NE(
                std::string(e.what()).find("WorldOptions.part, parts: " + std::to_string(part) +
                                           " of " + std::to_string(parts)),
                std::string::npos)
                << e.what();
        }
    }
}

TEST(PublicApi, AdvanceReachesTheTimeAndTheCallbackMayStopIt) {
    buoy::World w(buoy::load_scene(kDam));
    EXPECT_TRUE(w.advance_to(0.02));
    EXPECT_NEAR(w.time(), 0.02, 1e-9);
    const long steps = w.stats().steps;
    EXPECT_GT(steps, 1);
    int calls = 0;
    EXPECT_FALSE(w.advance(1.0, [&](const buoy::World& world) {
        EXPECT_EQ(&world, &w);
        return ++calls < 3;
    }));
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(w.stats().steps, steps + 3);
    EXPECT_LT(w.time(), 1.0);
    w.step();
    EXPECT_EQ(w.stats().steps, steps + 4);
    EXPECT_GT(w.last_time_step(), 0.0);
    EXPECT_GT(w.stats().mean_neighbours, 10.0);
    EXPECT_GT(w.stats().time_step_max, 0.0);
}

// The arrays are the world's own memory, one per component, all of one length.
TEST(PublicApi, ArraysAreViewsOfTheWorldsMemory) {
    buoy::World w(buoy::load_scene(kDam));
    w.advance_to(0.01);
    w.refresh();
    const size_t n = w.size();
    ASSERT_GT(n, 1000u);
    for (const std::span<const float> a :
         {w.x(), w.y(), w.z(), w.vx(), w.vy(), w.vz(), w.density(), w.pressure()})
        EXPECT_EQ(a.size(), n);
    EXPECT_EQ(w.ids().size(), n);
    // The same memory on every call until the world changes.
    EXPECT_EQ(w.x().data(), w.x().data());
    // Densities near rest after a refresh; every id once.
    double mean = 0.0;
    for (float rho : w.density()) mean += rho;
    EXPECT_NEAR(mean / double(n), 1000.0, 30.0);
    std::vector<uint32_t> ids = copy(w.ids());
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::unique(ids.begin(), ids.end()), ids.end());
}

// Bodies and probes as the scene names them; a floating ball's Archimedes draft is the
// sphere's cap for rho_s/rho_f = 0.5 (d = R: half the sphere under water).
TEST(PublicApi, BodiesProbesAndControls) {
    buoy::World w(buoy::load_scene(kBodies));
    ASSERT_EQ(w.body_count(), 2u);
    const std::vector<buoy::BodyView> bodies = w.bodies();
    EXPECT_EQ(bodies[0].name, "ball");
    EXPECT_EQ(bodies[1].name, "crate");
    EXPECT_NEAR(bodies[0].mass, 500.0 * 4.18879 * 0.05 * 0.05 * 0.05, 1e-3);
    ASSERT_TRUE(bodies[0].archimedes_draft.has_value());
    EXPECT_NEAR(*bodies[0].archimedes_draft, 0.05, 1e-6);
    ASSERT_TRUE(bodies[1].archimedes_draft.has_value());
    EXPECT_NEAR(*bodies[1].archimedes_draft, 0.7 * 0.06, 1e-6);
    EXPECT_THROW(w.body(2), std::out_of_range);
    w.drop_body(0, {0.2f, 0.3f, 0.15f});
    EXPECT_FLOAT_EQ(w.body(0).position.y, 0.3f);
    EXPECT_FLOAT_EQ(w.body(0).velocity.y, 0.0f);

    buoy::World dam(buoy::load_scene(kDam));
    const std::vector<buoy::ProbeValue> probes = dam.probes();
    ASSERT_EQ(probes.size(), 2u);
    EXPECT_EQ(probes[0].name, "H_back");
    EXPECT_EQ(probes[0].type, buoy::ProbeType::Height);
    EXPECT_NEAR(probes[0].value, 0.3, 0.03);  // the column's top
    EXPECT_EQ(probes[1].type, buoy::ProbeType::Pressure);
    const size_t before = dam.size();
    dam.pour(50);
    dam.advance_to(0.2);
    EXPECT_GE(dam.size(), before + 50);
}

// The live surface tension controls: a world switched to Akinci's model with its gamma and beta
// before its first step runs as one whose scene chose them (the same density method in both).
TEST(PublicApi, SurfaceTensionModelSwitchesLive) {
    auto scene = [](const std::string& tension) {
        return buoy::parse_scene(R"({
          "solver": {"particle_spacing": 0.002, "viscosity": 0.05, "density": "summation",
                     "surface_tension": )" +
                                     tension + R"(},
          "container": {"min": [0, 0, 0], "max": [0.03, 0.03, 0.03]},
          "fluid": [{"sphere": {"centre": [0.015, 0.008, 0.015], "radius": 0.006}}]})",
                                 "drop.json");
    };
    buoy::World chosen(scene(R"({"model": "akinci2013", "gamma": 5, "adhesion": 20})"));
    buoy::World switched(scene(R"({"model": "csf", "sigma": 0.07})"));
    switched.set_surface_tension_model(buoy::SurfaceTensionModel::Akinci2013);
    switched.set_surface_tension(5.0f);
    switched.set_adhesion(20.0f);
    for (int k = 0; k < 20; ++k) chosen.step(), switched.step();
    EXPECT_EQ(copy(chosen.y()), copy(switched.y()));
    // And back to CSF: another run from there on.
    switched.set_surface_tension_model(buoy::SurfaceTensionModel::Csf);
    switched.set_surface_tension(0.07f);
    for (int k = 0; k < 20; ++k) chosen.step(), switched.step();
    EXPECT_NE(copy(chosen.y()), copy(switched.y()));
}

TEST(PublicApi, WritersWriteWhatParaViewAndTheTablesRead) {
    const auto dir = fresh_folder("writers");
    buoy::World w(buoy::load_scene(kBodies));
    buoy::FrameSeries particles(dir.string(), "particles");
    buoy::FrameSeries surfaces(dir.string(), "bodies", buoy::FrameSeries::Content::Bodies);
    buoy::ProbeTable probes((dir / "probes.csv").string(), w);
    buoy::BodyTable bodies((dir / "bodies.csv").string());
    for (int frame = 0; frame < 3; ++frame) {
        w.advance_to(0.02 * frame);
        particles.write(w);
        surfaces.write(w);
        probes.write(w);
        bodies.write(w);
    }
    EXPECT_EQ(particles.frames(), 3u);
    const std::string pvd = read_text((dir / "particles.pvd").string());
    EXPECT_NE(pvd.find("particles_00002.vtu"), std::string::npos);
    const std::string vtu = read_text((dir / "particles_00000.vtu").string());
    EXPECT_NE(vtu.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
    EXPECT_NE(vtu.find("NumberOfPoints=\"" + std::to_string(w.size()) + "\""), std::string::npos);
    const std::string table = read_text((dir / "bodies.csv").string());
    EXPECT_EQ(table.rfind("time,name,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n", 0), 0u);
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 3 * 2);
    const std::string probe_rows = read_text((dir / "probes.csv").string());
    EXPECT_EQ(std::count(probe_rows.begin(), probe_rows.end(), '\n'), 1 + 3);
    buoy::write_particles_vtu(w, (dir / "one.vtu").string());
    buoy::write_bodies_vtu(w, (dir / "one_bodies.vtu").string());
    buoy::write_container_vtu(w, (dir / "container.vtu").string());
    for (const char* f : {"one.vtu", "one_bodies.vtu", "container.vtu"})
        EXPECT_GT(std::filesystem::file_size(dir / f), 500u) << f;
    EXPECT_THROW(buoy::write_particles_vtu(w, (dir / "no/such/folder.vtu").string()),
                 std::runtime_error);
}

// A checkpoint continues the run: a world read back from it takes the same steps as the
// world that wrote it (a scene without bodies: bit for bit).
TEST(PublicApi, CheckpointContinuesTheRun) {
    const auto dir = fresh_folder("checkpoint");
    const std::string path = (dir / "checkpoint.bin").string();
    buoy::World first(buoy::load_scene(kDam));
    first.advance_to(0.03);
    buoy::write_checkpoint(first, path);
    buoy::World second(buoy::load_scene(kDam));
    buoy::read_checkpoint(second, path);
    EXPECT_DOUBLE_EQ(second.time(), first.time());
    first.advance_to(0.06);
    second.advance_to(0.06);
    EXPECT_EQ(copy(second.x()), copy(first.x()));
    EXPECT_EQ(copy(second.vy()), copy(first.vy()));
    EXPECT_EQ(copy(second.ids()), copy(first.ids()));
    std::ofstream(dir / "junk.bin") << "not a checkpoint";
    try {
        buoy::read_checkpoint(second, (dir / "junk.bin").string());
        FAIL() << "junk was read as a checkpoint";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("junk.bin"), std::string::npos) << e.what();
    }
}

}  // namespace

// With the arrays kept in place, spans taken before the steps show the state after them, and
// the run is the same, bit for bit, as with the arrays swapped.
TEST(PublicApi, ArraysKeptInPlaceShowTheStateAfterTheSteps) {
    buoy::World swapped(buoy::load_scene(kDam));
    buoy::World kept(buoy::load_scene(kDam));
    kept.keep_arrays_in_place(true);
    EXPECT_GE(kept.particle_capacity(), kept.size() + 300);  // the nozzle's budget
    const std::span<const float> x = kept.x();
    const std::span<const uint32_t> ids = kept.ids();
    const size_t n = kept.size();
    for (int i = 0; i < 20; ++i) swapped.step(), kept.step();
    kept.refresh();
    swapped.refresh();
    EXPECT_EQ(kept.x().data(), x.data());
    EXPECT_EQ(kept.ids().data(), ids.data());
    ASSERT_GE(kept.size(), n);
    EXPECT_TRUE(std::equal(x.begin(), x.end(), kept.x().begin()));
    EXPECT_EQ(copy(kept.x()), copy(swapped.x()));
    EXPECT_EQ(copy(kept.vz()), copy(swapped.vz()));
    EXPECT_EQ(copy(kept.ids()), copy(swapped.ids()));
    // Swapped, the arrays move at a re-sort.
    const float* before = swapped.x().data();
    swapped.step();
    swapped.refresh();
    EXPECT_NE(swapped.x().data(), before);
}
