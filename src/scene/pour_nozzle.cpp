#include <algorithm>

#include "buoy/scene.hpp"

namespace buoy {

EmitterDef pour_nozzle(const WorldDef& scene) {
    const Aabb& tank = scene.container.box;
    const float s = scene.solver.particle_spacing;
    EmitterDef nozzle;
    nozzle.position = {0.5f * (tank.min.x + tank.max.x), tank.max.y - 3.0f * s,
                       0.5f * (tank.min.z + tank.max.z)};
    nozzle.direction = {0.0f, -1.0f, 0.0f};
    nozzle.radius = std::max(2.5f * s, 0.06f * std::min(tank.extent().x, tank.extent().z));
    nozzle.speed = 1.5f;
    return nozzle;
}

}  // namespace buoy
