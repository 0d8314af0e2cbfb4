#include "sph/probes.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace buoy {
namespace {

template <class F>
void for_each_fluid_neighbour(const GridGeometry& grid, const CellRanges& cells,
                              const FluidState& fluid, const KernelConstants& kernel, float px,
                              float py, float pz, F&& f) {
    for_each_neighbour(
        grid, cells, fluid.x.data(), fluid.y.data(), fluid.z.data(), px, py, pz, kernel.h2,
        [&](uint32_t j, float, float, float, float r2) { f(j, kernel.poly6_w(r2)); });
}

// The y between `wet` (c >= 0.5) and `dry` (c < 0.5) where the colour field crosses 0.5, by
// bisection.
float bisect_surface(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                     const KernelConstants& kernel, float x, float z, float wet, float dry) {
    for (int it = 0; it < 12; ++it) {
        const float mid = 0.5f * (wet + dry);
        (colour_field(grid, cells, fluid, kernel, x, mid, z) >= 0.5f ? wet : dry) = mid;
    }
    return 0.5f * (wet + dry);
}

}  // namespace

float colour_field(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                   const KernelConstants& kernel, float px, float py, float pz) {
    float c = 0.0f;
    for_each_fluid_neighbour(grid, cells, fluid, kernel, px, py, pz,
                             [&](uint32_t j, float w) { c += fluid.mass / fluid.density[j] * w; });
    return c;
}

float interpolate_pressure(const GridGeometry& grid, const CellRanges& cells,
                           const FluidState& fluid, const KernelConstants& kernel, float px,
                           float py, float pz) {
    float c = 0.0f, pc = 0.0f;
    for_each_fluid_neighbour(grid, cells, fluid, kernel, px, py, pz, [&](uint32_t j, float w) {
        const float vw = fluid.mass / fluid.density[j] * w;
        c += vw;
        pc += vw * fluid.pressure[j];
    });
    return c < 0.05f ? 0.0f : pc / c;
}

float face_pressure(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                    const KernelConstants& kernel, glm::vec3 centre, glm::vec3 normal,
                    float diameter, float spacing) {
    // Two unit vectors in the face's plane.
    const glm::vec3 other =
        std::abs(normal.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::vec3 u = glm::normalize(glm::cross(normal, other));
    const glm::vec3 v = glm::cross(normal, u);
    const float radius = 0.5f * diameter;
    const double area_per_point = 0.25 * double(spacing) * double(spacing);
    const int points = int(std::clamp(
        std::round(3.14159265 * double(radius) * double(radius) / area_per_point), 7.0, 256.0));
    // Point k at radius R sqrt((k + 1/2) / N), turned by the golden angle: equal areas.
    constexpr float kGoldenAngle = 2.39996323f;
    double sum = 0.0;
    for (int k = 0; k < points; ++k) {
        const float r = radius * std::sqrt((float(k) + 0.5f) / float(points));
        const float angle = kGoldenAngle * float(k);
        const glm::vec3 p = centre + r * (std::cos(angle) * u + std::sin(angle) * v);
        sum += interpolate_pressure(grid, cells, fluid, kernel, p.x, p.y, p.z);
    }
    return float(sum / points);
}

float surface_height(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                     const KernelConstants& kernel, float x, float z, float floor_y, float top_y,
                     float spacing) {
    const float step = 0.5f * spacing;
    float above = top_y;
    for (float y = top_y; y >= floor_y; y -= step) {
        if (colour_field(grid, cells, fluid, kernel, x, y, z) >= 0.5f)
            return bisect_surface(grid, cells, fluid, kernel, x, z, y, above) - floor_y;
        above = y;
    }
    return 0.0f;
}

float column_height(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                    const KernelConstants& kernel, float x, float z, float floor_y, float ground_y,
                    float top_y, float spacing) {
    const float step = 0.5f * spacing;
    // The first particle layer stands about half a spacing above the ground, where the
    // colour field, missing the wall's share, may stay below 0.5 in a thin layer: look up to
    // two spacings for the water.
    bool found = false;
    float wet = ground_y;
    for (float y = ground_y + 0.5f * step; y <= ground_y + 2.0f * spacing && y <= top_y; y += step)
        if (colour_field(grid, cells, fluid, kernel, x, y, z) >= 0.5f) {
            wet = y, found = true;
            break;
        }
    if (!found) return 0.0f;
    for (float y = wet + step; y <= top_y; y += step) {
        if (colour_field(grid, cells, fluid, kernel, x, y, z) < 0.5f)
            return bisect_surface(grid, cells, fluid, kernel, x, z, wet, y) - floor_y;
        wet = y;
    }
    return top_y - floor_y;  // water up to the top of the scan
}

}  // namespace buoy
