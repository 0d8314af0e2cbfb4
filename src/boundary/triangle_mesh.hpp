#pragma once
// Triangle surfaces for output (ParaView) and drawing: the container, the obstacles and, put
// there by bodies/body_surface.hpp, the bodies at their current poses.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

struct TriangleMesh {
    std::vector<glm::vec3> vertices;
    std::vector<glm::vec3> velocity;     // per vertex [m/s]
    std::vector<uint32_t> triangles;     // three vertex indices each
    std::vector<int32_t> triangle_body;  // index of the body (or part) each triangle belongs to

    // An axis-aligned box at rest, its triangles labelled `part`; without its top face when
    // open_top (an open tank).
    void append_box(const Aabb& box, int32_t part, bool open_top = false);
};

// Corner c of the box [-1, 1]^3: bit 0 is +x, bit 1 +y, bit 2 +z.
glm::vec3 unit_box_corner(int c);
// The box's twelve triangles over those corners, two per face, counter-clockwise seen from
// outside.
std::span<const uint32_t> box_triangles();

}  // namespace buoy
