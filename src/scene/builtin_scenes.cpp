#include "scene/builtin_scenes.hpp"

#include <algorithm>
#include <cmath>

namespace buoy {
namespace {

// seed20k: the design's measurement, a dam break of about 20,000 particles (18 x 36 x 30 =
// 19,440) in a 1 x 1 x 0.5 m tank and one ball (half as dense as water, on the floor in
// front of the column, which sweeps it away), WCSPH, fixed dt, support radius 2 x spacing,
// pressure coupling.
const char* kSeed20k = R"({
  "name": "seed20k",
  "duration": 0.2,
  "solver": {"particle_spacing": 0.0165, "viscosity": 0.01, "speed_of_sound": 35,
             "artificial_viscosity": 0.05,
             "time_step": {"mode": "fixed", "fixed": 0.0002, "max": 0.0002}},
  "container": {"min": [0, 0, 0], "max": [1, 1, 0.5]},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [0.297, 0.594, 0.495]}}],
  "bodies": [{"name": "ball", "shape": "sphere", "radius": 0.08, "density": 500,
              "position": [0.38, 0.08, 0.25]}],
  "output": {"fps": 10, "particles": "none"}
})";

struct BuiltinScene {
    const char* name;
    const char* json;
};
const BuiltinScene kBuiltinScenes[] = {{"seed20k", kSeed20k}};

}  // namespace

std::optional<std::string> builtin_scene_json(const std::string& name) {
    for (const BuiltinScene& s : kBuiltinScenes)
        if (name == s.name) return std::string(s.json);
    return std::nullopt;
}

std::string builtin_scene_names() {
    std::string names;
    for (const BuiltinScene& s : kBuiltinScenes)
        names += (names.empty() ? "" : ", ") + std::string(s.name);
    return names;
}

void rescale_to_particles(WorldDef& def, long particles) {
    double volume = 0.0;
    for (const auto& b : def.fluid) volume += b.volume();
    if (volume <= 0.0 || particles <= 0) return;
    const float old_spacing = def.solver.particle_spacing;
    const float spacing = float(std::cbrt(volume / double(particles)));
    def.solver.particle_spacing = spacing;
    if (def.solver.time_step_mode == TimeStepMode::Fixed) {
        def.solver.time_step_fixed *= spacing / old_spacing;
        def.solver.time_step_max = std::max(def.solver.time_step_max, def.solver.time_step_fixed);
    }
}

void switch_solver_method(WorldDef& def, const std::string& method) {
    if (method.empty() || method == def.solver.method) return;
    def.solver.method = method;
    if (def.solver.is_dfsph()) {
        def.solver.time_step_mode = TimeStepMode::Cfl;
        def.solver.time_step_max = std::max(def.solver.time_step_max, 0.005f);
    }
}

}  // namespace buoy
