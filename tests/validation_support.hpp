#pragma once
// Helpers shared by the validation tests.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene_loader.hpp"
#include "sim/simulation.hpp"
#include "test_options.hpp"

namespace buoy::testing {

// One measured value of an experiment's series.
struct Point {
    double time, value;
};

// The series of a data file under tests/data: '#' lines of source and units, a header, then
// rows "series,time,value", gathered by series in file order.
inline std::map<std::string, std::vector<Point>> read_experiment(const std::string& path) {
    std::ifstream in(path);
    std::map<std::string, std::vector<Point>> data;
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (header) {
            header = false;
            continue;
        }
        std::stringstream row(line);
        std::string series, t, v;
        std::getline(row, series, ','), std::getline(row, t, ','), std::getline(row, v, ',');
        data[series].push_back({std::stod(t), std::stod(v)});
    }
    return data;
}

inline Simulation world_from(const std::string& json) {
    return Simulation(parse_scene(json, "test-scene"), testing::test_options());
}

// Advances to time t in steps no longer than the solver chooses, calling after_step(world)
// after each.
template <class AfterStep>
void run_until(Simulation& world, double t, AfterStep&& after_step) {
    while (world.time() < t - 1e-12) {
        world.step(t - world.time());
        after_step(world);
    }
}
inline void run_until(Simulation& world, double t) {
    run_until(world, t, [](const Simulation&) {});
}

// The mean position of the fluid's particles.
inline std::array<double, 3> centroid(const FluidState& f) {
    double c[3] = {0, 0, 0};
    for (size_t i = 0; i < f.size(); ++i) c[0] += f.x[i], c[1] += f.y[i], c[2] += f.z[i];
    return {c[0] / double(f.size()), c[1] / double(f.size()), c[2] / double(f.size())};
}

// The total linear momentum of the fluid and the bodies [kg m/s].
inline glm::dvec3 total_momentum(const Simulation& w) {
    const FluidState& f = w.fluid();
    glm::dvec3 p(0.0);
    for (size_t i = 0; i < f.size(); ++i)
        p += double(f.mass) * glm::dvec3(f.vx[i], f.vy[i], f.vz[i]);
    for (size_t k = 0; k < w.bodies().size(); ++k)
        p += double(w.bodies().mass(k)) * glm::dvec3(w.bodies().state(k).velocity);
    return p;
}

struct Oscillation {
    std::vector<double> crossings;  // times the signal crossed its centre
    double period = 0.0;
    int half_periods = 0;
    double amplitude = 0.0;  // largest |x - centre| over the record
};

// The period of a signal x(t) swinging about `centre`, from its crossings of the centre, each
// placed by linear interpolation between samples: twice the least-squares slope of the
// crossing times against their count (every crossing counts, not only the first and the
// last). A crossing counts once the swing since the last one has reached a tenth of the
// record's largest, so that jitter about the centre, as the swing dies down, does not count
// as swings.
inline Oscillation measure_oscillation(const std::vector<double>& t, const std::vector<double>& x,
                                       double centre) {
    Oscillation o;
    for (double v : x) o.amplitude = std::max(o.amplitude, std::abs(v - centre));
    std::vector<double>& crossings = o.crossings;
    bool armed = true;
    for (size_t i = 1; i < x.size(); ++i) {
        const double a = x[i - 1] - centre, b = x[i] - centre;
        if (std::abs(b) > 0.1 * o.amplitude) armed = true;
        if (armed && (a < 0.0) != (b < 0.0)) {
            crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
            armed = std::abs(b) > 0.1 * o.amplitude;
        }
    }
    const size_t n = crossings.size();
    if (n < 2) return o;
    o.half_periods = int(n) - 1;
    double mean_k = 0.5 * double(n - 1), mean_t = 0.0;
    for (double c : crossings) mean_t += c / double(n);
    double skt = 0.0, skk = 0.0;
    for (size_t k = 0; k < n; ++k) {
        skt += (double(k) - mean_k) * (crossings[k] - mean_t);
        skk += (double(k) - mean_k) * (double(k) - mean_k);
    }
    o.period = 2.0 * skt / skk;
    return o;
}

}  // namespace buoy::testing
