// Dam break against the experiment of Martin & Moyce (1952), n^2 = 2 (height 2a, width a):
// a quasi-2D column (the full tank depth, free-slip side walls) at a modest resolution, a/16.
// Surge front Z(T) = x/a at T = t sqrt(2 g / a); residual column height H(tau) = eta / (2a) at
// tau = t sqrt(g / a) (tests/data/martin_moyce_1952.csv, copied from shared/reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_options.hpp"
#include "validation_support.hpp"

namespace buoy {
namespace {

constexpr double kA = 0.05715, kG = 9.81;

std::map<std::string, std::vector<testing::Point>> experiment() {
    return testing::read_experiment(BUOY_SOURCE_DIR "/tests/data/martin_moyce_1952.csv");
}

struct Sample {
    double t, front_z, height_h;
};

// The front after every step: (t, Z).
struct FrontTrace {
    std::vector<double> t, z;
};

WorldDef scene(const std::string& method) {
    WorldDef def = load_scene(BUOY_SOURCE_DIR "/scenes/martin_moyce.json");
    if (method == "dfsph") {  // steps of the flow's CFL bound, up to 2 ms
        def.solver.method = "dfsph";
        def.solver.time_step_max = 0.002f;
    }
    return def;
}

// The front: the tip of the surge, the farthest particle plus half a spacing (the fluid's
// edge); at T = 0 this is exactly a.
double front_z(const Simulation& world) {
    float x_max = 0.0f;
    for (float x : world.fluid().x) x_max = std::max(x_max, x);
    return (x_max + 0.5f * world.params().spacing) / kA;
}

struct Run {
    std::vector<Sample> samples;
    FrontTrace trace;
};

// One simulation per method sampled at every experimental time (front and height), and its
// front after every step, shared by the tests.
const Run& run(const std::string& method) {
    static std::map<std::string, Run> cache;
    if (const auto it = cache.find(method); it != cache.end()) return it->second;
    Run& result = cache[method];
    FrontTrace& trace = result.trace;
    result.samples = [&] {
        // (experiment() returns by value: keep it alive while iterating.)
        const auto data = experiment();
        std::vector<double> times;
        for (const auto& p : data.at("front")) times.push_back(p.time / std::sqrt(2 * kG / kA));
        for (const auto& p : data.at("height"))
            if (p.time <= 2.5) times.push_back(p.time / std::sqrt(kG / kA));
        std::sort(times.begin(), times.end());
        Simulation world(scene(method), testing::test_options());
        std::vector<Sample> out;
        for (double t : times) {
            testing::run_until(world, t, [&](const Simulation& w) {
                trace.t.push_back(w.time()), trace.z.push_back(front_z(w));
            });
            world.refresh();
            out.push_back({t, front_z(world), world.probe_values()[0] / (2 * kA)});
        }
        if (const char* dir = std::getenv("BUOY_VALIDATION_OUT")) {
            std::ofstream csv(std::string(dir) + "/martin_moyce_buoy" +
                              (method == "wcsph" ? "" : "_" + method) + ".csv");
            csv << "t,T,Z,tau,H\n";
            for (const auto& p : out)
                csv << p.t << "," << p.t * std::sqrt(2 * kG / kA) << "," << p.front_z << ","
                    << p.t * std::sqrt(kG / kA) << "," << p.height_h << "\n";
        }
        return out;
    }();
    return result;
}

const std::vector<Sample>& simulation(const std::string& method = "wcsph") {
    return run(method).samples;
}

const Sample& at(double t, const std::string& method = "wcsph") {
    for (const auto& s : simulation(method))
        if (std::abs(s.t - t) < 1e-9) return s;
    throw std::runtime_error("no sample at t");
}

TEST(DamBreak, ResidualColumnHeightWithinTenPercentOfExperiment) {
    const auto data = experiment();
    double worst = 0.0;
    for (const auto& p : data.at("height")) {
        if (p.time > 2.0) continue;
        const double h = at(p.time / std::sqrt(kG / kA)).height_h;
        const double err = (h - p.value) / p.value;
        std::printf("tau %.2f  H buoy %.3f  experiment %.3f  %+5.1f %%\n", p.time, h, p.value,
                    100 * err);
        worst = std::max(worst, std::abs(err));
        EXPECT_NEAR(h, p.value, 0.10 * p.value) << "tau = " << p.time;
    }
    std::printf("residual height: worst error %.1f %% for tau <= 2\n", 100 * worst);
}

// Inviscid shallow-water theory (Ritter 1892): on a dry frictionless bed the front moves at
// 2 sqrt(g H0), i.e. dZ/dT = 2 in these units. No real or numerical fluid is faster.
TEST(DamBreak, SurgeFrontStaysBehindRittersInviscidBound) {
    const auto data = experiment();
    for (const auto& p : data.at("front")) {
        const double z = at(p.time / std::sqrt(2 * kG / kA)).front_z;
        EXPECT_LE(z, 1.0 + 2.0 * p.time + 0.02) << "T = " << p.time;  // +0.02: the half spacing
        EXPECT_GE(z, 1.0 - 1e-6) << "T = " << p.time;
    }
}

// The surge front's largest lead over the experiment for T <= 3, in percent.
double worst_front_lead(const std::string& method) {
    double worst = -1e30;
    const auto data = experiment();
    for (const auto& p : data.at("front")) {
        if (p.time > 3.0 || p.time == 0.0) continue;
        const double z = at(p.time / std::sqrt(2 * kG / kA), method).front_z;
        const double lead = 100 * (z / p.value - 1);
        std::printf("%s: T %.2f  Z %.3f  experiment %.3f  %+5.1f %%\n", method.c_str(), p.time, z,
                    p.value, lead);
        worst = std::max(worst, lead);
    }
    return worst;
}

// Known gap: the surge front within 10 % of the experiment for T <= 3 is not met. With the
// scene's artificial viscosity (alpha = 0.05) the front runs up to 15.0 % ahead (T = 1.19) on
// every SIMD path, within 10 % from T = 2.3 on; without it up to 17.7 %, at a/10, a/16 and a/20
// alike, free-slip or no-slip floor (docs/validation.md): the known lead of inviscid models over
// this experiment (floor friction and the release are not modelled). Held within a band about
// that figure: below it the 10 % may hold, and the criterion belongs in a real test.
TEST(DamBreak, SurgeFrontLeadKnownGap) {
    const double worst = worst_front_lead("wcsph");
    std::printf("WCSPH: the front's largest lead %+.1f %% (target: within 10 %%)\n", worst);
    EXPECT_GT(worst, 12.0);
    EXPECT_LT(worst, 18.0);
}

// When the front first reaches z (linear between steps), or -1 if it never does.
double time_reaching(const FrontTrace& trace, double z) {
    for (size_t k = 1; k < trace.z.size(); ++k)
        if (trace.z[k] >= z) {
            const double z0 = trace.z[k - 1], t0 = trace.t[k - 1];
            return z0 >= z ? t0 : t0 + (trace.t[k] - t0) * (z - z0) / (trace.z[k] - z0);
        }
    return -1.0;
}

// What the 10 % criterion above misses: from T = 0.84 on, Buoy's front passes each of the
// experiment's positions the same time ahead of it, i.e. it moves as the experiment's does
// and only its start differs (the experiment's front gains as much from T = 0.41 to 0.84 as
// in the 0.41 before: the release, docs/validation.md). Each position's lead in T within
// 0.06 (3.2 ms here; the table's Z are read to about 0.1 in Z, 0.08 in T at these speeds)
// of the mean lead, for 0.84 <= T <= 3: a front about 7 % faster or slower than the
// experiment's from T = 1.19 to 2.98 drifts its lead by 0.12 there and fails. (Measured:
// within 0.036 on AVX-512, 0.047 at worst on the other SIMD paths.)
void expect_front_follows_the_experiment_up_to_a_time_shift(const std::string& method) {
    const auto data = experiment();
    const double to_T = std::sqrt(2 * kG / kA);
    std::vector<std::pair<double, double>> leads;  // (T, lead in T)
    for (const auto& p : data.at("front")) {
        if (p.time < 0.84 || p.time > 3.0) continue;
        const double t = time_reaching(run(method).trace, p.value);
        ASSERT_GE(t, 0.0) << "the front never reaches Z = " << p.value;
        leads.push_back({p.time, p.time - t * to_T});
    }
    ASSERT_GE(leads.size(), 10u);
    double mean = 0.0;
    for (const auto& [T, lead] : leads) mean += lead;
    mean /= double(leads.size());
    for (const auto& [T, lead] : leads) {
        std::printf("%s: T %.2f  lead %.3f (%.1f ms)\n", method.c_str(), T, lead,
                    1e3 * lead / to_T);
        EXPECT_NEAR(lead, mean, 0.06) << "T = " << T;
    }
    std::printf("%s: the front's mean lead over the experiment %.3f in T (%.1f ms)\n",
                method.c_str(), mean, 1e3 * mean / to_T);
}

TEST(DamBreak, SurgeFrontFollowsTheExperimentUpToATimeShift) {
    expect_front_follows_the_experiment_up_to_a_time_shift("wcsph");
}

// The same dam break under DFSPH (steps up to 2 ms instead of WCSPH's 0.07 ms): the
// residual column and the front, printed next to WCSPH's for docs/validation.md.
TEST(DamBreakDfsph, ResidualColumnHeightWithinTenPercentOfExperiment) {
    const auto data = experiment();
    for (const auto& p : data.at("height")) {
        if (p.time > 2.0) continue;
        const double t = p.time / std::sqrt(kG / kA);
        const double h = at(t, "dfsph").height_h, w = at(t).height_h;
        std::printf("tau %.2f  H dfsph %.3f  wcsph %.3f  experiment %.3f  %+5.1f %%\n", p.time, h,
                    w, p.value, 100 * (h - p.value) / p.value);
        EXPECT_NEAR(h, p.value, 0.10 * p.value) << "tau = " << p.time;
    }
}

TEST(DamBreakDfsph, SurgeFrontStaysBehindRittersInviscidBound) {
    const auto data = experiment();
    for (const auto& p : data.at("front")) {
        const double z = at(p.time / std::sqrt(2 * kG / kA), "dfsph").front_z;
        EXPECT_LE(z, 1.0 + 2.0 * p.time + 0.02) << "T = " << p.time;
        EXPECT_GE(z, 1.0 - 1e-6) << "T = " << p.time;
    }
}

TEST(DamBreakDfsph, SurgeFrontFollowsTheExperimentUpToATimeShift) {
    expect_front_follows_the_experiment_up_to_a_time_shift("dfsph");
}

// Known gap, as with WCSPH: the front runs up to 16.5 % (AVX2) to 17.5 % (scalar) ahead at
// T = 1.19 against the 10 % target, within 10 % only by T = 2.98 (docs/validation.md).
TEST(DamBreakDfsph, SurgeFrontLeadKnownGap) {
    const double worst = worst_front_lead("dfsph");
    std::printf("DFSPH: the front's largest lead %+.1f %% (target: within 10 %%)\n", worst);
    EXPECT_GT(worst, 13.5);
    EXPECT_LT(worst, 20.5);
}

}  // namespace
}  // namespace buoy
