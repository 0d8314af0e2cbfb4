#include "boundary/triangle_mesh.hpp"

#include <iterator>

namespace buoy {
namespace {

// The top face (+y) is triangles 6 and 7.
constexpr uint32_t kBoxTriangles[] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                      2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
constexpr size_t kBoxTopFirst = 18, kBoxTopEnd = 24;

}  // namespace

glm::vec3 unit_box_corner(int c) {
    return {c & 1 ? 1.0f : -1.0f, c & 2 ? 1.0f : -1.0f, c & 4 ? 1.0f : -1.0f};
}

std::span<const uint32_t> box_triangles() {
    return kBoxTriangles;
}

void TriangleMesh::append_box(const Aabb& box, int32_t part, bool open_top) {
    const uint32_t base = uint32_t(vertices.size());
    const glm::vec3 centre = 0.5f * (box.min + box.max), half = 0.5f * (box.max - box.min);
    for (int c = 0; c < 8; ++c) {
        vertices.push_back(centre + half * unit_box_corner(c));
        velocity.push_back(glm::vec3(0.0f));
    }
    for (size_t k = 0; k < std::size(kBoxTriangles); ++k) {
        if (open_top && k >= kBoxTopFirst && k < kBoxTopEnd) continue;
        triangles.push_back(base + kBoxTriangles[k]);
    }
    triangle_body.resize(triangles.size() / 3, part);
}

}  // namespace buoy
