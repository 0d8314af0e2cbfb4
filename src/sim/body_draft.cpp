#include "sim/body_draft.hpp"

#include <algorithm>
#include <limits>

#include "bodies/body_surface.hpp"

namespace buoy {

double body_draft(Simulation& world, size_t body) {
    const RigidBodies& bodies = world.bodies();
    const BodyState& b = bodies.state(body);
    const BodyDef& def = bodies.def(body);
    const Aabb& tank = world.def().container.box;
    const float inset = 1.5f * world.params().spacing;
    const float cx = b.position.x - tank.min.x < tank.max.x - b.position.x ? tank.max.x - inset
                                                                           : tank.min.x + inset;
    const float cz = b.position.z - tank.min.z < tank.max.z - b.position.z ? tank.max.z - inset
                                                                           : tank.min.z + inset;
    double lowest = double(b.position.y - def.radius);
    if (def.shape != BodyShape::Sphere) {
        TriangleMesh surface;
        append_body_surface(surface, def, b, 0);
        lowest = std::numeric_limits<double>::infinity();
        for (const glm::vec3& v : surface.vertices) lowest = std::min(lowest, double(v.y));
    }
    return world.surface_height_at(cx, cz, HeightMode::Highest) - lowest;
}

}  // namespace buoy
