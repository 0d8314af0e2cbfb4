#include "sph/grid.hpp"

#include <limits>

#include <omp.h>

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
    ranges.start.resize(cells + 1);
    // Small sets (a body's particles) on one thread: the team costs more than it saves.
    const int threads = n >= 8192 ? omp_get_max_threads() : 1;
    plan.cursor.resize(size_t(threads) * cells);
    size_t kept = 0;
    // One parallel region: the barriers order the phases, the thread count is fixed inside.
#pragma omp parallel num_threads(threads) reduction(+ : kept)
    {
        const size_t team = size_t(omp_get_num_threads());
        const size_t t = size_t(omp_get_thread_num());
        // This thread's share of the particles and of the cells.
        const size_t begin = n * t / team, end = n * (t + 1) / team;
        const size_t cell_begin = cells * t / team, cell_end = cells * (t + 1) / team;
        uint32_t* count = plan.cursor.data() + t * cells;
        std::fill(count, count + cells, 0u);
        for (size_t i = begin; i < end; ++i) {
            uint32_t k;
            if (grid.key_of(x[i], y[i], z[i], k)) {
                plan.keys[i] = k;
                ++count[k];
                ++kept;
            } else {
                plan.keys[i] = outside;
            }
        }
#pragma omp barrier
        // Cell totals over the threads, for this thread's cells.
        for (size_t c = cell_begin; c < cell_end; ++c) {
            uint32_t total = 0;
            for (size_t u = 0; u < team; ++u) total += plan.cursor[u * cells + c];
            ranges.start[c + 1] = total;
        }
#pragma omp barrier
#pragma omp single
        {
            ranges.start[0] = 0;
            for (size_t c = 0; c < cells; ++c) ranges.start[c + 1] += ranges.start[c];
        }
        // Each thread's insertion point in each of its cells: after the cell's start and the
        // earlier threads' shares.
        for (size_t c = cell_begin; c < cell_end; ++c) {
            uint32_t at = ranges.start[c];
            for (size_t u = 0; u < team; ++u) {
                const uint32_t share = plan.cursor[u * cells + c];
                plan.cursor[u * cells + c] = at;
                at += share;
            }
        }
#pragma omp barrier
#pragma omp single
        plan.new_to_old.resize(ranges.start[cells]);
        for (size_t i = begin; i < end; ++i) {
            const uint32_t k = plan.keys[i];
            if (k != outside) plan.new_to_old[count[k]++] = uint32_t(i);
        }
    }
    plan.removed = n - kept;
}

}  // namespace buoy
