#include "buoy/mesh_shape.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "base/human_bytes.hpp"
#include "base/read_file.hpp"
#include "buoy/scene.hpp"

namespace buoy {
namespace {

// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
glm::vec3 closest_on_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const float denom = 1.0f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// Each vertex's first vertex at the same position: files often repeat a corner for each face
// it belongs to (with other normals or texture coordinates).
std::vector<uint32_t> welded_vertices(const std::vector<glm::vec3>& vertices) {
    std::map<std::array<float, 3>, uint32_t> first;
    std::vector<uint32_t> weld(vertices.size());
    for (size_t v = 0; v < vertices.size(); ++v)
        weld[v] = first.try_emplace({vertices[v].x, vertices[v].y, vertices[v].z}, uint32_t(v))
                      .first->second;
    return weld;
}

// Triangles with two corners at one position have no area: they add nothing to the volume
// or the surface, and would make the edge check below see edges of no length.
void drop_degenerate_triangles(const std::vector<uint32_t>& weld,
                               std::vector<uint32_t>& triangles) {
    size_t kept = 0;
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = weld[triangles[t]], b = weld[triangles[t + 1]],
                       c = weld[triangles[t + 2]];
        if (a == b || b == c || a == c) continue;
        for (int k = 0; k < 3; ++k) triangles[kept + k] = triangles[t + k];
        kept += 3;
    }
    triangles.resize(kept);
}

// A closed surface wound one way round: every edge is crossed as often in one direction as in
// the other (once each way on a manifold mesh). An open surface, or a triangle wound against
// its neighbours, makes the volume, the inside test and the signed distance meaningless.
bool check_closed(const std::vector<uint32_t>& weld, const std::vector<uint32_t>& triangles,
                  std::string& error) {
    std::map<std::pair<uint32_t, uint32_t>, int> crossings;  // (low, high): +1 up, -1 down
    for (size_t t = 0; t < triangles.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = weld[triangles[t + k]], b = weld[triangles[t + (k + 1) % 3]];
            crossings[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
        }
    for (const auto& [edge, balance] : crossings)
        if (balance != 0) {
            error = "is not a closed surface wound one way round: the edge from vertex " +
                    std::to_string(edge.first + 1) + " to vertex " +
                    std::to_string(edge.second + 1) +
                    (std::abs(balance) == 1 ? " has a face on one side only"
                                            : ": the faces beside it are wound against each other");
            return false;
        }
    return true;
}

}  // namespace

float MeshShape::winding_number(glm::vec3 p) const {
    // Sum of the solid angles of the triangles seen from p (Van Oosterom & Strackee 1983).
    double total = 0.0;
    for (size_t t = 0; t < triangles.size(); t += 3) {
        const glm::dvec3 a = glm::dvec3(vertices[triangles[t]] - p);
        const glm::dvec3 b = glm::dvec3(vertices[triangles[t + 1]] - p);
        const glm::dvec3 c = glm::dvec3(vertices[triangles[t + 2]] - p);
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        const double det = glm::dot(a, glm::cross(b, c));
        const double div =
            la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
        total += 2.0 * std::atan2(det, div);
    }
    return float(total / (4.0 * 3.14159265358979323846));
}

float MeshShape::signed_distance(glm::vec3 p, glm::vec3& normal) const {
    float best = std::numeric_limits<float>::infinity();
    glm::vec3 closest(0.0f);
    size_t best_t = 0;
    for (size_t t = 0; t < triangles.size(); t += 3) {
        const glm::vec3 q = closest_on_triangle(
            p, vertices[triangles[t]], vertices[triangles[t + 1]], vertices[triangles[t + 2]]);
        const glm::vec3 d = p - q;
        const float d2 = glm::dot(d, d);
        if (d2 < best) best = d2, closest = q, best_t = t;
    }
    const bool inside = winding_number(p) > 0.5f;
    const float dist = std::sqrt(best);
    if (dist > 1e-9f) {
        normal = (p - closest) / dist;
        if (inside) normal = -normal;
    } else {
        const glm::vec3 a = vertices[triangles[best_t]], b = vertices[triangles[best_t + 1]],
                        c = vertices[triangles[best_t + 2]];
        normal = glm::normalize(glm::cross(b - a, c - a));
    }
    return inside ? -dist : dist;
}

std::shared_ptr<const MeshShape> make_mesh_shape(std::vector<glm::vec3> vertices,
                                                 std::vector<uint32_t> triangles,
                                                 std::string& error) {
    for (size_t v = 0; v < vertices.size(); ++v)
        if (!std::isfinite(vertices[v].x) || !std::isfinite(vertices[v].y) ||
            !std::isfinite(vertices[v].z)) {
            error =
                "has a vertex that is not a finite number (vertex " + std::to_string(v + 1) + ")";
            return nullptr;
        }
    const std::vector<uint32_t> weld = welded_vertices(vertices);
    drop_degenerate_triangles(weld, triangles);
    if (triangles.size() < 12) {
        error = "has fewer than 4 triangles: not a closed surface";
        return nullptr;
    }
    if (!check_closed(weld, triangles, error)) return nullptr;
    // Volume, centre and second moments from signed tetrahedra with the origin
    // (divergence theorem): C = sum v/20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
    double volume = 0.0;
    glm::dvec3 first(0.0);
    glm::dmat3 second(0.0);
    for (size_t t = 0; t < triangles.size(); t += 3) {
        const glm::dvec3 a(vertices[triangles[t]]), b(vertices[triangles[t + 1]]),
            c(vertices[triangles[t + 2]]);
        const double v = glm::dot(a, glm::cross(b, c)) / 6.0;
        const glm::dvec3 s = a + b + c;
        volume += v;
        first += v * s / 4.0;
        second += (v / 20.0) * (glm::outerProduct(a, a) + glm::outerProduct(b, b) +
                                glm::outerProduct(c, c) + glm::outerProduct(s, s));
    }
    if (volume < 0.0) {  // inside out: flip every triangle
        for (size_t t = 0; t < triangles.size(); t += 3)
            std::swap(triangles[t + 1], triangles[t + 2]);
        volume = -volume, first = -first, second = -second;
    }
    if (!(volume > 0.0)) {
        error = "encloses no volume: not a closed surface";
        return nullptr;
    }
    auto mesh = std::make_shared<MeshShape>();
    const glm::dvec3 centre = first / volume;
    const glm::dmat3 central = second - volume * glm::outerProduct(centre, centre);
    const double trace = central[0][0] + central[1][1] + central[2][2];
    mesh->unit_inertia = glm::mat3(trace * glm::dmat3(1.0) - central);
    mesh->volume = float(volume);
    mesh->obj_centre = glm::vec3(centre);
    for (glm::vec3& v : vertices) {
        v -= glm::vec3(centre);
        mesh->bounding_radius = std::max(mesh->bounding_radius, glm::length(v));
    }
    mesh->vertices = std::move(vertices);
    mesh->triangles = std::move(triangles);
    return mesh;
}

void MeshShape::bounds(glm::vec3& lo, glm::vec3& hi) const {
    lo = glm::vec3(std::numeric_limits<float>::max());
    hi = glm::vec3(-std::numeric_limits<float>::max());
    for (const glm::vec3& v : vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
}

glm::dvec3 MeshShape::sampling_lattice(float spacing) const {
    glm::vec3 lo, hi;
    bounds(lo, hi);
    glm::dvec3 n;
    for (int a = 0; a < 3; ++a)
        n[a] = std::max(1.0, double(std::ceil((hi[a] - lo[a]) / spacing - 1e-3f)));
    return n;
}

std::shared_ptr<const MeshShape> load_obj_mesh(const std::string& path, float scale,
                                               std::string& error) {
    std::string text;
    switch (read_file(path, text, kMaxMeshFileBytes)) {
        case ReadFile::ok:
            break;
        case ReadFile::cannot_open:
            error = "cannot read OBJ file '" + path + "'";
            return nullptr;
        case ReadFile::too_large:
            error = "OBJ file '" + path + "' is larger than " +
                    human_bytes(double(kMaxMeshFileBytes)) + ", the limit for a mesh file";
            return nullptr;
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    // From the text, with no material text: a body needs no materials, and a file's
    // "mtllib" line must not make it read another file (/dev/zero never ends).
    if (!reader.ParseFromString(text, "", config)) {
        error = "cannot read OBJ file '" + path + "'";
        if (!reader.Error().empty()) {
            std::string why = reader.Error();
            why.erase(std::remove(why.begin(), why.end(), '\n'), why.end());
            error += ": " + why;
        }
        return nullptr;
    }
    const auto& xyz = reader.GetAttrib().vertices;
    std::vector<glm::vec3> vertices;
    for (size_t i = 0; i + 2 < xyz.size(); i += 3)
        vertices.push_back(scale * glm::vec3(xyz[i], xyz[i + 1], xyz[i + 2]));
    std::vector<uint32_t> triangles;
    for (const auto& shape : reader.GetShapes())
        for (const auto& index : shape.mesh.indices) {
            if (index.vertex_index < 0 || size_t(index.vertex_index) >= vertices.size()) {
                error = "OBJ file '" + path + "' has a face with a bad vertex index";
                return nullptr;
            }
            triangles.push_back(uint32_t(index.vertex_index));
        }
    std::string why;
    auto mesh = make_mesh_shape(std::move(vertices), std::move(triangles), why);
    if (!mesh) error = "OBJ file '" + path + "' " + why;
    return mesh;
}

}  // namespace buoy
