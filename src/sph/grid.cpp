#include "sph/grid.hpp"

#include <limits>

namespace buoy {

GridGeometry GridGeometry::covering(glm::vec3 lo, glm::vec3 hi, float support, int z_split) {
    GridGeometry g;
    g.origin = lo;
    g.cell = support;
    g.inv_cell = 1.0f / support;
    g.z_split = std::max(1, z_split);
    g.inv_cell_z = float(g.z_split) / support;
    const glm::vec3 extent = hi - lo;
    g.nx = std::max(1, int(std::ceil(extent.x / support)));
    g.ny = std::max(1, int(std::ceil(extent.y / support)));
    g.nz = std::max(1, int(std::ceil(extent.z * g.inv_cell_z)));
    return g;
}

bool GridGeometry::key_of(float x, float y, float z, uint32_t& out) const {
    const float fx = (x - origin.x) * inv_cell;
    const float fy = (y - origin.y) * inv_cell;
    const float fz = (z - origin.z) * inv_cell_z;
    // Written so that NaN fails every comparison and is reported as outside.
    if (!(fx >= 0.0f && fy >= 0.0f && fz >= 0.0f)) return false;
    if (!(fx < float(nx) && fy < float(ny) && fz < float(nz))) return false;
    const int i = std::min(int(fx), nx - 1), j = std::min(int(fy), ny - 1),
              k = std::min(int(fz), nz - 1);
    out = key(i, j, k);
    return true;
}

void plan_cell_sort(const GridGeometry& grid, const std::vector<float>& x,
                    const std::vector<float>& y, const std::vector<float>& z, SortPlan& plan,
                    CellRanges& ranges) {
    constexpr uint32_t outside = std::numeric_limits<uint32_t>::max();
    const size_t n = x.size();
    const size_t cells = grid.cell_count();
    plan.keys.resize(n);
    const long ln = long(n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < ln; ++i) {
        uint32_t k;
        plan.keys[size_t(i)] =
            grid.key_of(x[size_t(i)], y[size_t(i)], z[size_t(i)], k) ? k : outside;
    }

    // Histogram, exclusive prefix sum, stable scatter.
    ranges.start.assign(cells + 1, 0u);
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i) {
        if (plan.keys[i] != outside) {
            ++ranges.start[plan.keys[i] + 1];
            ++kept;
        }
    }
    for (size_t c = 0; c < cells; ++c) ranges.start[c + 1] += ranges.start[c];
    plan.removed = n - kept;
    plan.new_to_old.resize(kept);
    plan.cursor.assign(ranges.start.begin(), ranges.start.end() - 1);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t k = plan.keys[i];
        if (k != outside) plan.new_to_old[plan.cursor[k]++] = uint32_t(i);
    }
}

}  // namespace buoy
