// libFuzzer entry point that composes scenes the loader accepts, from the input bytes, so
// that the solver itself is fuzzed (most raw inputs to scene_fuzzer.cpp end in the parser):
// random containers (now and then shaken), blocks, obstacles, nozzles, bodies, methods,
// couplings and time steps, with now and then an extreme value (1e-30, 1e30, float's largest).
// Clang only, configured with -DBUOY_FUZZ=ON; see README.md, "Fuzzing".
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "exercise_scene.hpp"

namespace {

using nlohmann::json;

// Mostly a value in [lo, hi]; one time in 16 an extreme of either sign or a tiny one.
double pick(FuzzedDataProvider& in, double lo, double hi) {
    if (in.ConsumeIntegralInRange<int>(0, 15) == 0) {
        static const double extremes[] = {0.0,    1e-30,   -1e-30, 1e30, -1e30,
                                          3.4e38, -3.4e38, 1e-45,  1e6,  -1e6};
        return in.PickValueInArray(extremes);
    }
    return lo + (hi - lo) * in.ConsumeProbability<double>();
}

json vec(FuzzedDataProvider& in, double lo, double hi) {
    return json::array({pick(in, lo, hi), pick(in, lo, hi), pick(in, lo, hi)});
}

// A box inside [0, extent] on each axis.
json box_in(FuzzedDataProvider& in, const double extent[3]) {
    json lo = json::array(), hi = json::array();
    for (int k = 0; k < 3; ++k) {
        const double a = extent[k] * in.ConsumeProbability<double>();
        const double b = extent[k] * in.ConsumeProbability<double>();
        lo.push_back(std::min(a, b));
        hi.push_back(std::max(a, b));
    }
    return {{"min", lo}, {"max", hi}};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    const double spacing = pick(in, 0.01, 0.1);
    const double extent[3] = {pick(in, 0.05, 1.0), pick(in, 0.05, 1.0), pick(in, 0.05, 1.0)};
    json solver = {{"method", in.ConsumeBool() ? "dfsph" : "wcsph"},
                   {"particle_spacing", spacing},
                   {"viscosity", pick(in, 0.0, 0.1)},
                   {"gravity", vec(in, -20.0, 20.0)}};
    if (in.ConsumeBool()) solver["support_factor"] = pick(in, 1.0, 3.0);
    if (in.ConsumeBool()) solver["speed_of_sound"] = pick(in, 1.0, 100.0);
    if (in.ConsumeBool()) solver["surface_tension"] = pick(in, 0.0, 1.0);
    if (in.ConsumeBool()) solver["artificial_viscosity"] = pick(in, 0.0, 0.5);
    if (in.ConsumeBool()) solver["rest_density"] = pick(in, 1.0, 2000.0);
    if (in.ConsumeBool()) solver["kernel"] = in.PickValueInArray({"cubic", "poly6-spiky"});
    if (in.ConsumeBool()) {
        json eos = {{"type", in.PickValueInArray({"tait", "linear"})}};
        if (in.ConsumeBool()) eos["gamma"] = pick(in, 1.0, 7.0);
        if (in.ConsumeBool()) eos["stiffness"] = pick(in, 1.0, 1e5);
        solver["equation_of_state"] = eos;
    }
    if (in.ConsumeBool()) solver["surface_threshold"] = pick(in, 0.0, 100.0);
    if (in.ConsumeBool())
        solver["dfsph"] = {{"density_error", pick(in, 1e-5, 0.05)},
                           {"divergence_error", pick(in, 1e-5, 0.05)},
                           {"max_iterations", in.ConsumeIntegralInRange(1, 200)},
                           {"min_iterations", in.ConsumeIntegralInRange(0, 3)},
                           {"warm_start", in.ConsumeBool()},
                           {"boundary", in.ConsumeBool() ? "pressure" : "mirror"}};
    if (in.ConsumeBool())
        solver["time_step"] = {{"mode", "fixed"}, {"fixed", pick(in, 1e-5, 1e-2)}};
    else
        solver["time_step"] = {
            {"mode", "cfl"}, {"cfl", pick(in, 0.05, 1.0)}, {"max", pick(in, 1e-4, 1e-2)}};
    json scene = {{"duration", 0.01},
                  {"solver", solver},
                  {"container",
                   {{"min", {0, 0, 0}},
                    {"max", {extent[0], extent[1], extent[2]}},
                    {"open_top", in.ConsumeBool()},
                    {"slip", in.ConsumeBool() ? "free" : "no-slip"}}},
                  {"output", {{"fps", 100}, {"particles", "vtk"}}}};
    const int blocks = in.ConsumeIntegralInRange(0, 3);
    for (int k = 0; k < blocks; ++k) {
        json b = {{"box", box_in(in, extent)}};
        if (in.ConsumeBool()) b["velocity"] = vec(in, -5.0, 5.0);
        scene["fluid"].push_back(b);
    }
    const int obstacles = in.ConsumeIntegralInRange(0, 2);
    for (int k = 0; k < obstacles; ++k) scene["obstacles"].push_back({{"box", box_in(in, extent)}});
    if (in.ConsumeBool()) {
        json e = {{"position", vec(in, 0.0, extent[1])},
                  {"direction", vec(in, -1.0, 1.0)},
                  {"radius", pick(in, 0.005, 0.1)},
                  {"speed", pick(in, 0.1, 5.0)},
                  {"max_particles", in.ConsumeIntegralInRange(0, 2000)}};
        if (in.ConsumeBool()) e["rate"] = pick(in, 1.0, 1e5);
        if (in.ConsumeBool()) e["start"] = pick(in, 0.0, 0.01);
        if (in.ConsumeBool()) e["stop"] = pick(in, 0.0, 0.02);
        scene["emitters"].push_back(e);
    }
    const int bodies = in.ConsumeIntegralInRange(0, 2);
    for (int k = 0; k < bodies; ++k) {
        json b = {{"name", "b" + std::to_string(k)}, {"position", vec(in, 0.0, extent[0])}};
        if (in.ConsumeBool())
            b["density"] = pick(in, 10.0, 3000.0);
        else
            b["mass"] = pick(in, 0.001, 100.0);
        if (in.ConsumeBool()) b["hold_until"] = pick(in, 0.0, 0.01);
        if (in.ConsumeBool()) b["friction"] = pick(in, 0.0, 1.0);
        if (in.ConsumeBool()) b["restitution"] = pick(in, 0.0, 1.0);
        if (in.ConsumeBool()) {
            b["shape"] = "sphere";
            b["radius"] = pick(in, 0.005, 0.3);
        } else {
            b["shape"] = "box";
            b["size"] = vec(in, 0.005, 0.3);
        }
        if (in.ConsumeBool()) b["velocity"] = vec(in, -5.0, 5.0);
        if (in.ConsumeBool()) b["angular_velocity"] = vec(in, -50.0, 50.0);
        if (in.ConsumeBool())
            b["orientation"] = {pick(in, -1, 1), pick(in, -1, 1), pick(in, -1, 1), pick(in, -1, 1)};
        if (in.ConsumeBool()) b["dynamic"] = false;
        scene["bodies"].push_back(b);
    }
    if (bodies > 0 && in.ConsumeBool())
        scene["coupling"] = {{"method", in.ConsumeBool() ? "impulse" : "pressure"},
                             {"slip", in.ConsumeBool() ? "free" : "no-slip"},
                             {"restitution", pick(in, 0.0, 1.0)}};
    const int probes = in.ConsumeIntegralInRange(0, 2);
    for (int k = 0; k < probes; ++k) {
        if (in.ConsumeBool())
            scene["probes"].push_back(
                {{"name", "h" + std::to_string(k)},
                 {"type", "height"},
                 {"position", {pick(in, 0, extent[0]), pick(in, 0, extent[2])}}});
        else
            scene["probes"].push_back({{"name", "p" + std::to_string(k)},
                                       {"type", "pressure"},
                                       {"position", vec(in, 0.0, extent[1])}});
    }
    // Last, so that the corpus's earlier inputs keep the scenes they made.
    if (in.ConsumeBool()) {
        json motion = {{"axis", vec(in, -1.0, 1.0)},
                       {"amplitude", pick(in, 0.0, 0.2)},
                       {"frequency", pick(in, 0.01, 50.0)}};
        if (in.ConsumeBool()) motion["start"] = pick(in, 0.0, 0.01);
        if (in.ConsumeBool()) motion["cycles"] = 0.5 * in.ConsumeIntegralInRange(1, 6);
        scene["container"]["motion"] = motion;
    }
    // Gauges and sensor faces, and probe rows between frames: after the rest, for the same
    // reason.
    if (scene.contains("probes"))
        for (json& probe : scene["probes"]) {
            if (!in.ConsumeBool()) continue;
            if (probe["type"] == "height")
                probe["mode"] = in.ConsumeBool() ? "column" : "highest";
            else
                probe.update({{"diameter", pick(in, 1e-3, 0.5)}, {"normal", vec(in, -1.0, 1.0)}});
        }
    if (in.ConsumeBool()) scene["output"]["probe_fps"] = pick(in, 1.0, 1e4);
    // BUOY_FUZZ_PRINT=1 buoy_world_fuzzer CRASH-FILE prints the scene a crash came from.
    if (std::getenv("BUOY_FUZZ_PRINT")) std::fprintf(stderr, "%s\n", scene.dump().c_str());
    buoy::fuzz::exercise_scene(scene.dump(), "fuzz.json", 2e4, 5, true);
    return 0;
}
