// Height probes read as gauges: "column" (the default) reads the water standing on the
// ground under the point and ignores what flies above it; "highest" reads the highest point
// where the colour field reaches 0.5. Measured on worlds at rest, built and not stepped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "buoy/scene.hpp"
#include "io/csv_writer.hpp"
#include "io/probe_means.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy {
namespace {

// A 0.6 x 0.8 x 0.3 tank at spacing 0.02 with `fluid` blocks and `extra` keys, and a column
// and a highest probe at each of two points: (0.1, 0.15) and (0.5, 0.15).
std::vector<double> probe_heights(const std::string& fluid, const std::string& extra = "") {
    const std::string scene = R"({"solver": {"particle_spacing": 0.02},
        "container": {"min": [0, 0, 0], "max": [0.6, 0.8, 0.3]},
        "fluid": [)" + fluid + R"(],
        "probes": [{"name": "near_column", "type": "height", "position": [0.1, 0.15]},
                   {"name": "near_highest", "type": "height", "mode": "highest",
                    "position": [0.1, 0.15]},
                   {"name": "far_column", "type": "height", "mode": "column",
                    "position": [0.5, 0.15]},
                   {"name": "far_highest", "type": "height", "mode": "highest",
                    "position": [0.5, 0.15]}])" +
                              extra + "}";
    Simulation world(parse_scene(scene, "probes.json"), testing::test_options());
    return world.probe_values();
}

const std::string kLayer = R"({"box": {"min": [0, 0, 0], "max": [0.6, 0.1, 0.3]}})";
// A block of water in the air above the far point.
const std::string kBlob = R"({"box": {"min": [0.4, 0.4, 0.05], "max": [0.6, 0.5, 0.25]}})";

// Within a spacing of the water's top (the colour field's 0.5 sits about half a spacing
// inside the last particle layer's reach).
constexpr double kWithin = 0.02;

TEST(HeightProbes, AColumnGaugeReadsTheWaterUnderASheetAboveIt) {
    const std::vector<double> h = probe_heights(kLayer + ", " + kBlob);
    EXPECT_NEAR(h[0], 0.1, kWithin);  // no blob there: both modes read the layer
    EXPECT_NEAR(h[1], 0.1, kWithin);
    EXPECT_NEAR(h[2], 0.1, kWithin);  // the column: the layer, not the blob above it
    EXPECT_NEAR(h[3], 0.5, kWithin);  // the highest point: the blob's top
    EXPECT_NEAR(h[0], h[2], 1e-3);    // the same layer read the same at both points
}

TEST(HeightProbes, AColumnGaugeOnADryFloorReadsZeroUnderSpray) {
    const std::vector<double> h = probe_heights(kBlob);
    EXPECT_EQ(h[0], 0.0);
    EXPECT_EQ(h[1], 0.0);
    EXPECT_EQ(h[2], 0.0);             // dry at the floor
    EXPECT_NEAR(h[3], 0.5, kWithin);  // what flies above counts for "highest"
}

TEST(HeightProbes, AColumnStandsOnAnObstacleUnderThePoint) {
    // A block 0.1 m tall under the far point, the water 0.2 m deep around and over it: the
    // column starts on the block's top and reads the water's height above the floor.
    const std::string water = R"({"box": {"min": [0, 0, 0], "max": [0.6, 0.2, 0.3]}})";
    const std::vector<double> h = probe_heights(
        water, R"(, "obstacles": [{"box": {"min": [0.4, 0, 0.05], "max": [0.6, 0.1, 0.25]}}])");
    EXPECT_NEAR(h[0], 0.2, kWithin);
    EXPECT_NEAR(h[2], 0.2, kWithin);
    EXPECT_NEAR(h[2], h[3], 1e-3);  // no spray: the two modes agree
}

// The loader's message for a 1 m tank with these probes (a JSON list's items), or "accepted".
std::string probes_error_of(const std::string& probes, const std::string& file) {
    try {
        parse_scene(R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1]},
                        "fluid": [{"box": {"min": [0, 0, 0], "max": [1, 0.2, 1]}}],
                        "probes": [)" +
                        probes + "]}",
                    file);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "accepted";
}

TEST(HeightProbes, AModeOtherThanColumnOrHighestIsRefused) {
    EXPECT_EQ(probes_error_of(R"({"name": "H", "type": "height", "mode": "top",
                                  "position": [0.5, 0.5]})",
                              "mode.json"),
              "mode.json: probes[0].mode: must be \"column\" or \"highest\" (got \"top\")");
    const std::string pressure_mode = probes_error_of(
        R"({"name": "P", "type": "pressure", "mode": "column", "position": [0.5, 0.1, 0.5]})",
        "mode.json");
    EXPECT_NE(pressure_mode.find("probes[0].mode: is for height probes only"), std::string::npos)
        << pressure_mode;
}

// A sensor's face needs both its diameter and its wall's normal, on a pressure probe only.
TEST(PressureSensors, AFaceTakesADiameterAndANormal) {
    const auto error_of = [](const std::string& probe) {
        return probes_error_of(probe, "sensor.json");
    };
    const std::string at = R"("name": "S", "type": "pressure", "position": [0, 0.1, 0.5])";
    EXPECT_EQ(error_of("{" + at + R"(, "diameter": 0.05})"),
              "sensor.json: probes[0].diameter: a sensor's face takes both \"diameter\" and "
              "\"normal\" (got 0.05)");
    EXPECT_EQ(error_of("{" + at + R"(, "diameter": -1, "normal": [1, 0, 0]})"),
              "sensor.json: probes[0].diameter: must be > 0 and at most the container's size "
              "[m] (got -1)");
    EXPECT_EQ(error_of("{" + at + R"(, "diameter": 0.05, "normal": [0, 0, 0]})"),
              "sensor.json: probes[0].normal: must be a non-zero direction (got [0,0,0])");
    EXPECT_EQ(error_of(R"({"name": "H", "type": "height", "position": [0.5, 0.5],
                           "diameter": 0.05})"),
              "sensor.json: probes[0].diameter: is for pressure probes only (got 0.05)");
    EXPECT_EQ(error_of("{" + at + R"(, "diameter": 0.05, "normal": [2, 0, 0]})"), "accepted");
    const WorldDef def =
        parse_scene(R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1]}, "probes": [{)" + at +
                        R"(, "diameter": 0.05, "normal": [0, 0, -3]}],
            "fluid": [{"box": {"min": [0, 0, 0], "max": [1, 0.2, 1]}}]})",
                    "sensor.json");
    EXPECT_EQ(def.probes[0].normal, glm::vec3(0, 0, -1));  // made a unit vector
    EXPECT_FLOAT_EQ(def.probes[0].diameter, 0.05f);
}

// probes.csv at output.probe_fps: each row the mean of the values taken within its interval,
// an interval without a value repeating the latest, the last row at the run's end; and a
// checkpoint's copy continues the rows as if nothing had stopped.
TEST(ProbeMeans, RowsAreIntervalMeansOfTheValuesTaken) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const std::string whole = (dir / "buoy_probe_means_whole.csv").string();
    const std::string split = (dir / "buoy_probe_means_split.csv").string();
    // Values at step starts: 0, 1 ms, ..., in 4 ms intervals (250 rows a second), then a
    // step of 10 ms that leaves two intervals without a value.
    const std::vector<double> times = {0.0,   0.001, 0.002, 0.003, 0.004, 0.005,
                                       0.006, 0.007, 0.008, 0.018, 0.019};
    const auto value = [](double t) {
        return std::vector<double>{1000.0 * t, t > 0.0065 ? 9.0 : 1.0};
    };
    {
        CsvWriter out(whole, {"time", "a", "b"});
        ProbeMeans means(250.0, 2);
        for (double t : times) means.add(t, value(t), out);
        means.finish(0.02, value(0.02), out);
    }
    // The same, stopped after t = 0.005 and continued from a saved copy.
    uint64_t bytes = 0;
    std::string saved;
    {
        CsvWriter out(split, {"time", "a", "b"});
        ProbeMeans means(250.0, 2);
        for (double t : times)
            if (t <= 0.005) means.add(t, value(t), out);
        saved = means.save();
        bytes = out.bytes();
        means.add(0.006, value(0.006), out);  // written after the checkpoint: cut off
    }
    {
        CsvWriter out(split, bytes);
        ProbeMeans means(250.0, 2);
        means.restore(saved);
        for (double t : times)
            if (t > 0.005) means.add(t, value(t), out);
        means.finish(0.02, value(0.02), out);
    }
    std::ifstream a(whole), b(split);
    const std::string text((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string again((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, again);
    // Rows: t = 0 (the value at 0), 0.004 (mean of 1..4 ms), 0.008 (5..8 ms: b's peak of 9
    // at 7 and 8 ms is in it, where a row per frame would have missed it), 0.012 and 0.016
    // (no value taken: the latest, at 8 ms), 0.02 (18, 19 and the end's 20 ms).
    EXPECT_EQ(text, "time,a,b\n0,0,1\n0.004,2.5,1\n0.008,6.5,5\n0.012,8,9\n0.016,8,9\n0.02,19,9\n");
    EXPECT_THROW(ProbeMeans(250.0, 3).restore(saved), std::runtime_error);
    std::filesystem::remove(whole);
    std::filesystem::remove(split);
}

}  // namespace
}  // namespace buoy
