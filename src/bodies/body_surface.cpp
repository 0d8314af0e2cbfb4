#include "bodies/body_surface.hpp"

#include <cmath>
#include <iterator>

namespace buoy {
void append_body_surface(TriangleMesh& mesh, const BodyDef& shape, const BodyState& state,
                         int32_t body) {
    const uint32_t base = uint32_t(mesh.vertices.size());
    std::vector<glm::vec3> local;
    std::vector<uint32_t> tris;
    if (shape.shape == BodyShape::Sphere) {
        // Latitude-longitude sphere: poles plus (rings x segments) vertices.
        const int rings = 12, segments = 24;
        const float pi = 3.14159265f;
        local.push_back({0.0f, shape.radius, 0.0f});
        for (int r = 1; r < rings; ++r) {
            const float theta = pi * float(r) / float(rings);
            for (int s = 0; s < segments; ++s) {
                const float phi = 2.0f * pi * float(s) / float(segments);
                local.push_back(shape.radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                         std::cos(theta),
                                                         std::sin(theta) * std::sin(phi)));
            }
        }
        local.push_back({0.0f, -shape.radius, 0.0f});
        auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + s % segments); };
        const uint32_t south = uint32_t(local.size() - 1);
        for (int s = 0; s < segments; ++s) {
            tris.insert(tris.end(), {0u, ring(1, s + 1), ring(1, s)});
            for (int r = 1; r + 1 < rings; ++r)
                tris.insert(tris.end(), {ring(r, s), ring(r, s + 1), ring(r + 1, s + 1), ring(r, s),
                                         ring(r + 1, s + 1), ring(r + 1, s)});
            tris.insert(tris.end(), {south, ring(rings - 1, s), ring(rings - 1, s + 1)});
        }
    } else if (shape.shape == BodyShape::Mesh) {
        local = shape.mesh->vertices;
        tris = shape.mesh->triangles;
    } else {
        for (int c = 0; c < 8; ++c) local.push_back(0.5f * shape.size * unit_box_corner(c));
        tris.assign(box_triangles().begin(), box_triangles().end());
    }
    for (const glm::vec3& p : local) {
        const glm::vec3 w = state.position + state.orientation * p;
        mesh.vertices.push_back(w);
        mesh.velocity.push_back(state.velocity_at(w));
    }
    for (uint32_t t : tris) mesh.triangles.push_back(base + t);
    mesh.triangle_body.insert(mesh.triangle_body.end(), tris.size() / 3, body);
}

TriangleMesh body_surfaces(const RigidBodies& bodies) {
    TriangleMesh mesh;
    for (size_t k = 0; k < bodies.size(); ++k)
        append_body_surface(mesh, bodies.def(k), bodies.state(k), int32_t(k));
    return mesh;
}

}  // namespace buoy
