#include "bodies/body_surface.hpp"

#include <cmath>

namespace buoy {

void TriangleMesh::append(const BodyDef& shape, const BodyState& state, int32_t body) {
    const uint32_t base = uint32_t(vertices.size());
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
        for (int c = 0; c < 8; ++c)
            local.push_back(
                0.5f * shape.size *
                glm::vec3(c & 1 ? 1.0f : -1.0f, c & 2 ? 1.0f : -1.0f, c & 4 ? 1.0f : -1.0f));
        // Two triangles per face, counter-clockwise seen from outside.
        tris = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    }
    for (const glm::vec3& p : local) {
        const glm::vec3 w = state.position + state.orientation * p;
        vertices.push_back(w);
        velocity.push_back(state.velocity_at(w));
    }
    for (uint32_t t : tris) triangles.push_back(base + t);
    triangle_body.insert(triangle_body.end(), tris.size() / 3, body);
}

}  // namespace buoy
