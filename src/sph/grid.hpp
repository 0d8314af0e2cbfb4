#pragma once
// Uniform neighbour grid over a bounded domain: cells of the support radius h across x and y
// and of h / z_split along z, linear key i*NY*NZ + j*NZ + k (the design's formula), particles
// counting-sorted by key so that each cell, and each run of consecutive z-cells, is a
// contiguous index range. The neighbours of a particle lie in 9 such runs (3 x 3 columns),
// each 2 h + h / z_split long: thinner z-cells trim the candidates at the runs' ends (27 h^3
// of candidate volume at z_split = 1, 22.5 h^3 at 2, for a sphere of 4.19 h^3).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "base/padded_vector.hpp"
#include "base/resize_with_headroom.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

struct GridGeometry {
    glm::vec3 origin{0.0f};
    float cell = 1.0f;  // across x and y: the support radius
    float inv_cell = 1.0f;
    int z_split = 1;  // z-cells per support radius
    float inv_cell_z = 1.0f;
    int nx = 1, ny = 1, nz = 1;
    // A window of a larger grid (window()) holds that grid's cells [i0, i0 + nx) x [j0, j0 +
    // ny) x [k0, k0 + nz), keyed from 0 as a grid of its own: a point's cell is found from the
    // larger grid's origin, so that it is the same cell, exactly, in both. 0 for a whole grid.
    int i0 = 0, j0 = 0, k0 = 0;

    static GridGeometry covering(glm::vec3 lo, glm::vec3 hi, float support, int z_split = 1);
    // The window of this grid's cells that covers the box [lo, hi], clipped to the grid, its
    // first x-cell a multiple of `x_multiple` (kColumnPhaseCycle).
    GridGeometry window(glm::dvec3 lo, glm::dvec3 hi, int x_multiple = 1) const;

    size_t cell_count() const { return size_t(nx) * size_t(ny) * size_t(nz); }
    uint32_t key(int i, int j, int k) const { return uint32_t((i * ny + j) * nz + k); }
    float cell_z() const { return cell / float(z_split); }
    // Cell coordinate along one axis, of the cells [first, first + n), clamped into them (for
    // queries), from 0; NaN gives 0. (Truncation is the floor here: values below `first`, which
    // is at least 0, have returned already.)
    static int clamped_coord(float v, float o, float inv, int first, int n) {
        const float c = (v - o) * inv;
        if (!(c >= float(first))) return 0;
        return c >= float(first + n) ? n - 1 : int(c) - first;
    }
    // True and the key when the point lies inside the domain (NaN is outside): the definition,
    // which the sort's assign_keys (sph/grid.cpp) computes without branches and the grid tests
    // check the sort against.
    bool key_of(float x, float y, float z, uint32_t& out) const {
        const float fx = (x - origin.x) * inv_cell;
        const float fy = (y - origin.y) * inv_cell;
        const float fz = (z - origin.z) * inv_cell_z;
        // Written so that NaN fails every comparison and is reported as outside.
        if (!(fx >= float(i0) && fy >= float(j0) && fz >= float(k0))) return false;
        if (!(fx < float(i0 + nx) && fy < float(j0 + ny) && fz < float(k0 + nz))) return false;
        const int i = std::min(int(fx), i0 + nx - 1) - i0, j = std::min(int(fy), j0 + ny - 1) - j0,
                  k = std::min(int(fz), k0 + nz - 1) - k0;
        out = key(i, j, k);
        return true;
    }
    glm::vec3 lower() const {
        return origin + glm::vec3(cell * float(i0), cell * float(j0), cell_z() * float(k0));
    }
    glm::vec3 upper() const {
        return origin +
               glm::vec3(cell * float(i0 + nx), cell * float(j0 + ny), cell_z() * float(k0 + nz));
    }
};

// The SIMD passes take a set's x-columns in 2 or 3 phases, column c in phase c mod 2 or 3
// (particle_blocks.hpp), and the phases fix the order in which a particle's pair sums are
// added: a window of a grid whose first x-column is a multiple of 6 adds them as the whole
// grid does.
constexpr int kColumnPhaseCycle = 6;

// Prefix array over cells: cell c holds sorted indices [start[c], start[c + 1]).
struct CellRanges {
    std::vector<uint32_t> start;
    // After a sort: start[c] is 0 for c <= lo and `total` for c >= hi, so the next sort of
    // as many particles rewrites only what lies between (see plan_cell_sort).
    bool window = false;
    uint32_t lo = 0, hi = 0, total = 0;
    // Where one process's arrays hold this set's first particle, up to the widest SIMD vector
    // (16): 0 but for a split run's fluid, whose first cell one process holds later in its
    // arrays, and a split run's walls near its region (Simulation::fit_to_region). The SIMD
    // sums lay out a run that ends within the arrays' first vector as one process does
    // (for_each_candidate_vector_in), so that their lanes round alike.
    uint32_t first_index = 0;
    // With a window: start[c] for c <= lo (0 but for plan_sorted_window_ranges).
    uint32_t below = 0;
};

// Result of sorting one particle set: which old index lands at each new index.
struct SortPlan {
    std::vector<uint32_t> keys;        // per old particle; UINT32_MAX when outside
    std::vector<uint32_t> new_to_old;  // size = particles kept
    // Per cell: its count, then its insertion point while scattering.
    std::vector<uint32_t> cursor;
    // Per thread, over its share of the particles: those whose cells another thread takes.
    std::vector<uint32_t> migrants;
    // Per thread, a cache line apart: the smallest and largest key of its particles and the
    // other figures that the threads of one sort exchange.
    std::vector<uint32_t> key_spans;
    size_t removed = 0;
};

// Counting sort of particles by cell (stable, O(n + cells), no allocation once warm), on all
// threads: each thread takes one contiguous share of the particles and one run of cells,
// the cells from its first particle's on. The particles were sorted by cell a step before and
// move less than a cell a step, so nearly all of a thread's particles land in its own cells:
// each thread counts, sums and scatters into its own cells, and hands the few others over.
// It scatters in old index order, so the order is the serial stable one for any thread
// count. Particles outside the domain are dropped from new_to_old and counted in removed.
// Only the cells between the smallest and largest key are counted and summed, and of the
// ranges outside them only what the last sort into the same ranges left otherwise is
// rewritten. A small set
// (a body's particles: a few hundred among tens of thousands of cells) is sorted on one
// thread: the same order and ranges, in O(n + extent).
// The cell keys run on the target `simd` names (cell_keys.hpp).
void plan_cell_sort(const GridGeometry& grid, const ParticleFloats& x, const ParticleFloats& y,
                    const ParticleFloats& z, SortPlan& plan, CellRanges& ranges,
                    const SimdChoice& simd);

// The stable order by cell of a set, on one thread, counting over its occupied cells only
// (a body's particles): plan.keys, new_to_old and removed, as plan_cell_sort orders them,
// without the cell ranges.
struct KeySpan;
KeySpan order_small_set(const GridGeometry& grid, const ParticleFloats& x, const ParticleFloats& y,
                        const ParticleFloats& z, SortPlan& plan, const SimdChoice& simd);

// The cell ranges over `window` (a window of `whole`) of a set sorted by the whole grid's
// keys (`whole_keys`, ascending, one per particle; the set may hold particles outside the
// window): each run of a window's column that lies inside the window holds the particles of
// its cells, at their places in the whole set. A run that reaches the window's last z-cell
// may hold particles beyond it too, which lie outside the window.
void plan_sorted_window_ranges(const GridGeometry& whole, const GridGeometry& window,
                               const std::vector<uint32_t>& whole_keys, CellRanges& ranges);

// One array to gather: out[i] = in[new_to_old[i]] (Array: a std::vector of any allocator).
template <class Array>
struct GatherPair {
    const Array* in;
    Array* out;
};
template <class Array>
GatherPair<Array> gather_pair(const Array& in, Array& out) {
    return {&in, &out};
}

// out[i] = in[new_to_old[i]] for every kept particle, for each (in, out) pair, in one pass over
// the order (one OpenMP region for all the arrays of a set).
template <class... T>
void gather(const std::vector<uint32_t>& new_to_old, GatherPair<T>... arrays) {
    const long n = long(new_to_old.size());
    (resize_with_headroom(*arrays.out, size_t(n)), ...);
    // A small set (a body's particles) on one thread: the team costs more than it saves.
#pragma omp parallel for schedule(static) if (n > 4096)
    for (long i = 0; i < n; ++i) {
        const uint32_t from = new_to_old[size_t(i)];
        (((*arrays.out)[size_t(i)] = (*arrays.in)[from]), ...);
    }
}

// out[i] = in[i] for each (in, out) pair, in one parallel pass: a gathered set copied back into
// arrays that must stay where they are.
template <class... T>
void copy_arrays(size_t n, GatherPair<T>... arrays) {
    (resize_with_headroom(*arrays.out, n), ...);
#pragma omp parallel for schedule(static) if (n > 4096)
    for (long i = 0; i < long(n); ++i) (((*arrays.out)[size_t(i)] = (*arrays.in)[size_t(i)]), ...);
}

// The up to 9 contiguous index ranges (columns of 2 z_split + 1 z-cells) that cover the
// cells within one support radius of the cell containing (px, py, pz), empty ones left out;
// queries outside the grid are clamped.
struct NeighbourRuns {
    uint32_t begin[9];
    uint32_t end[9];
    int count = 0;
    uint32_t first_index = 0;  // CellRanges::first_index of the set
};

// The clamped cell coordinates of a query point: equal coordinates give equal runs.
struct CellCoords {
    int i, j, k;
    bool operator==(const CellCoords&) const = default;
};
inline CellCoords query_cell(const GridGeometry& g, float px, float py, float pz) {
    return {GridGeometry::clamped_coord(px, g.origin.x, g.inv_cell, g.i0, g.nx),
            GridGeometry::clamped_coord(py, g.origin.y, g.inv_cell, g.j0, g.ny),
            GridGeometry::clamped_coord(pz, g.origin.z, g.inv_cell_z, g.k0, g.nz)};
}

// How many of the points [first, end) from first on lie in first's query cell before one
// does not: they all have the same neighbour runs.
inline size_t same_cell_count(const GridGeometry& g, const float* x, const float* y, const float* z,
                              size_t first, size_t end) {
    const CellCoords c = query_cell(g, x[first], y[first], z[first]);
    size_t n = 1;
    while (first + n < end && query_cell(g, x[first + n], y[first + n], z[first + n]) == c) ++n;
    return n;
}

// Always inlined: it runs once per particle and set in every neighbour loop.
__attribute__((always_inline)) inline NeighbourRuns neighbour_runs(const GridGeometry& g,
                                                                   const CellRanges& ranges,
                                                                   float px, float py, float pz) {
    const CellCoords c = query_cell(g, px, py, pz);
    const int ci = c.i, cj = c.j, ck = c.k;
    const int i0 = std::max(ci - 1, 0), i1 = std::min(ci + 1, g.nx - 1);
    const int j0 = std::max(cj - 1, 0), j1 = std::min(cj + 1, g.ny - 1);
    const int k0 = std::max(ck - g.z_split, 0), k1 = std::min(ck + g.z_split, g.nz - 1);
    NeighbourRuns runs;
    runs.first_index = ranges.first_index;
    // A small set (a body) knows the keys it occupies: none of them between the lowest and the
    // highest key around the point, no run (most of the fluid is far from the bodies).
    if (ranges.window && (g.key(i1, j1, k1) < ranges.lo || g.key(i0, j0, k0) >= ranges.hi))
        return runs;
    const uint32_t* start = ranges.start.data();
    for (int i = i0; i <= i1; ++i) {
        for (int j = j0; j <= j1; ++j) {
            const uint32_t begin = start[g.key(i, j, k0)];
            const uint32_t end = start[g.key(i, j, k1) + 1];
            if (begin < end) {
                runs.begin[runs.count] = begin;
                runs.end[runs.count] = end;
                ++runs.count;
            }
        }
    }
    return runs;
}

// Calls run(begin, end) for each of the neighbour_runs around (px, py, pz), in order.
template <class Run>
inline void for_each_neighbour_run(const GridGeometry& g, const CellRanges& ranges, float px,
                                   float py, float pz, Run&& run) {
    const NeighbourRuns runs = neighbour_runs(g, ranges, px, py, pz);
    for (int r = 0; r < runs.count; ++r) run(runs.begin[r], runs.end[r]);
}

// Calls visit(j, dx, dy, dz, r2) for every particle j of a cell-sorted set (positions x, y, z)
// with r2 = |p - x_j|^2 < radius2, where (dx, dy, dz) = p - x_j: the one neighbour loop that
// every SPH sum is written with.
template <class Visit>
inline void for_each_neighbour(const GridGeometry& g, const CellRanges& ranges, const float* x,
                               const float* y, const float* z, float px, float py, float pz,
                               float radius2, Visit&& visit) {
    for_each_neighbour_run(g, ranges, px, py, pz, [&](uint32_t begin, uint32_t end) {
        for (uint32_t j = begin; j < end; ++j) {
            const float dx = px - x[j], dy = py - y[j], dz = pz - z[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            if (r2 < radius2) visit(j, dx, dy, dz, r2);
        }
    });
}

}  // namespace buoy
