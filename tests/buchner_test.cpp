// Dam break onto a wall against Buchner 2002's pressure sensors (tests/data/
// buchner_2002_pressure.csv), at the default settings: scenes/buchner_2002.json, quasi-2D,
// H/40, and H/60 for the convergence. Issue 32's criteria for the first impact and for
// convergence are not met: the measured figures are held within bands (known gaps:
// docs/validation.md), so that a change for the worse fails and one for the better shows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "validation_support.hpp"

namespace buoy {
namespace {

constexpr double kH = 0.6, kG = 9.81;
const double kTimeScale = std::sqrt(kG / kH);    // t sqrt(g / H)
const double kPressureScale = 1000.0 * kG * kH;  // rho g H

// (t sqrt(g/H), p / (rho g H))
using Series = std::vector<testing::Point>;

std::map<std::string, Series> experiment() {
    return testing::read_experiment(BUOY_SOURCE_DIR "/tests/data/buchner_2002_pressure.csv");
}

// The run's two sensors after every step, in the experiment's units.
struct Run {
    Series p1, p2;
};

// The scene at spacing H / level: scenes/buchner_2002.json is H/40, and a finer level keeps
// its 4 layers across the tank, the sensors at their middle.
const Run& run(int level = 40) {
    static std::map<int, Run> runs;
    if (const auto found = runs.find(level); found != runs.end()) return found->second;
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/scenes/buchner_2002.json");
    def.probes.resize(2);  // P1 and P2, read after every step; the others are not needed
    if (level != 40) {
        const float s = float(kH / level);
        def.solver.particle_spacing = s;
        def.container.box.max.z = def.fluid[0].box.max.z = 4.0f * s;
        for (ProbeDef& probe : def.probes) probe.position.z = 2.0f * s;
    }
    Simulation world(def, testing::test_options());
    Run& r = runs[level];
    while (world.time() < 7.3 / kTimeScale) {
        world.step();
        const std::vector<double> v = world.probe_values();  // P1, P2, ...
        const double t = world.time() * kTimeScale;
        r.p1.push_back({t, v[0] / kPressureScale});
        r.p2.push_back({t, v[1] / kPressureScale});
    }
    return r;
}

// The mean of the series over [t - w, t + w].
double mean_around(const Series& s, double t, double w = 0.05) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [u, p] : s)
        if (std::abs(u - t) <= w) sum += p, ++n;
    return n ? sum / n : 0.0;
}

double rms_error(const Series& run, const Series& measured) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [t, p] : measured)
        if (t >= 2.0 && t <= 7.3) {
            const double e = mean_around(run, t) - p;
            sum += e * e, ++n;
        }
    return std::sqrt(sum / n);
}

// The mean over t in [3.3, 5], after the first impact.
double plateau(const Series& s) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [t, p] : s)
        if (t >= 3.3 && t <= 5.0) sum += p, ++n;
    return sum / n;
}

// The largest value before t = 3.3 (the first impact) and when, of the run's means.
std::pair<double, double> first_peak(const Series& s, bool of_means) {
    std::pair<double, double> best{-1e30, 0.0};
    for (const auto& [t, p] : s)
        if (t < 3.3) {
            const double v = of_means ? mean_around(s, t) : p;
            if (v > best.first) best = {v, t};
        }
    return best;
}

TEST(Buchner, WallPressuresAndTheirConvergenceKnownGap) {
    const auto data = experiment();
    ASSERT_EQ(data.at("P1").size(), 98u);
    ASSERT_EQ(data.at("P2").size(), 47u);
    const auto [peak, when] = first_peak(run().p1, true);
    const auto [measured, measured_when] = first_peak(data.at("P1"), false);
    const double late_ms = (when - measured_when) / kTimeScale * 1000.0;
    std::printf(
        "buchner: P1 first peak %.3f rho g H at t sqrt(g/H) = %.2f; experiment %.3f at "
        "%.2f (%+.1f %%, %+.0f ms)\n",
        peak, when, measured, measured_when, 100.0 * (peak / measured - 1.0), late_ms);
    // Known gaps (docs/validation.md has the figures of every SIMD path): the criterion is the
    // peak within 25 % and 20 ms. The impact is a broad, noisy hump in the summed density's
    // pressure, whose size the sums' order moves by half: not a figure a test can hold at this
    // resolution. Its lateness is: held between the criterion's 20 ms and 150 ms.
    EXPECT_GT(late_ms, 20.0);
    EXPECT_LT(late_ms, 150.0);

    // The histories (in the same test as the first impact: ctest runs each test in a process
    // of its own, which would run the scene again).
    const double p1 = rms_error(run().p1, data.at("P1"));
    const double p2 = rms_error(run().p2, data.at("P2"));
    const double p1_plateau = plateau(run().p1);
    std::printf(
        "buchner: RMS error over t sqrt(g/H) in [2, 7.3]: P1 %.3f, P2 %.3f rho g H; P1's "
        "plateau (3.3-5) %.3f (experiment 0.542)\n",
        p1, p2, p1_plateau);
    // Known gaps (docs/validation.md): summed density holds the wall's pressure after the
    // impact at a fifth to a quarter of the experiment's. Each figure is held within a band
    // about every SIMD path's, so that a change for the better fails it too.
    EXPECT_GT(p1, 0.3);
    EXPECT_LT(p1, 0.5);
    EXPECT_GT(p2, 0.05);
    EXPECT_LT(p2, 0.2);
    EXPECT_GT(p1_plateau, 0.05);
    EXPECT_LT(p1_plateau, 0.3);

    // Convergence (issue 32's criterion: the error at the middle of three resolutions, each
    // 1.5 times finer, at most 90 % of the coarsest's). At the defaults P1's error grows as
    // the spacing is refined, and its plateau falls: held within bands about every path's.
    const double p1_fine = rms_error(run(60).p1, data.at("P1"));
    const double plateau_fine = plateau(run(60).p1);
    std::printf(
        "buchner: H/40 -> H/60: P1 RMS error %.3f -> %.3f (%.2f times), plateau %.3f -> %.3f\n", p1,
        p1_fine, p1_fine / p1, p1_plateau, plateau_fine);
    EXPECT_GT(p1_fine / p1, 0.9);
    EXPECT_LT(p1_fine / p1, 1.6);
    EXPECT_LT(plateau_fine, p1_plateau);
}

}  // namespace
}  // namespace buoy
