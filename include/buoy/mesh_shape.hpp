#pragma once
// A closed triangle mesh as a rigid body's shape (read from an OBJ file): its mass
// properties, and the inside test and signed distance the fluid coupling needs.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace buoy {

struct MeshShape {
    std::vector<glm::vec3> vertices;  // body frame: the origin is the centre of mass
    std::vector<uint32_t> triangles;  // three vertex indices each, counter-clockwise outside
    float volume = 0.0f;              // [m^3]
    glm::mat3 unit_inertia{0.0f};     // inertia tensor about the centre for density 1
    float bounding_radius = 0.0f;     // largest vertex distance from the centre
    glm::vec3 obj_centre{0.0f};       // the centre of mass in the OBJ file's frame (scaled)

    // Signed distance from the local point p to the surface (negative inside), and the
    // outward normal there.
    float signed_distance(glm::vec3 p, glm::vec3& normal) const;
    // Generalised winding number: 1 inside a closed, consistently oriented mesh, 0 outside.
    float winding_number(glm::vec3 p) const;
    // The box around the vertices (body frame).
    void bounds(glm::vec3& lo, glm::vec3& hi) const;
    // Points per axis of the lattice of `spacing` over that box that body sampling tests one
    // by one (a whole number of spacings when the extent is one); doubles, since the loader
    // counts them before any size limit applies.
    glm::dvec3 sampling_lattice(float spacing) const;
};

// Builds the shape from triangles in any frame: recentred at the centre of mass; the
// orientation of the triangles is made outward if the whole mesh is inside out. Returns null
// and sets `error` for a mesh that encloses no volume.
std::shared_ptr<const MeshShape> make_mesh_shape(std::vector<glm::vec3> vertices,
                                                 std::vector<uint32_t> triangles,
                                                 std::string& error);

// Reads an OBJ file (faces are triangulated), scaled about the file's origin. Returns null and
// sets `error` when the file cannot be read or encloses no volume.
std::shared_ptr<const MeshShape> load_obj_mesh(const std::string& path, float scale,
                                               std::string& error);

}  // namespace buoy
