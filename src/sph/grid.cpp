#include "sph/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "sph/cell_keys.hpp"

namespace buoy {

GridGeometry GridGeometry::covering(glm::vec3 lo, glm::vec3 hi, float support, int z_split) {
    GridGeometry g;
    g.origin = lo;
    g.cell = support;
    g.inv_cell = 1.0f / support;
    g.z_split = std::max(1, z_split);
    g.inv_cell_z = float(g.z_split) / support;
    const glm::vec3 extent = hi - lo;
    // Counts beyond an int (a container of 1e38 m) are clamped, not converted (undefined):
    // check_size in sim/simulation.cpp then refuses the grid by its number of cells. NaN too.
    auto cells_along = [](float n) {
        return n < 2.0e9f ? std::max(1, int(std::ceil(n))) : std::numeric_limits<int>::max();
    };
    g.nx = cells_along(extent.x / support);
    g.ny = cells_along(extent.y / support);
    g.nz = cells_along(extent.z * g.inv_cell_z);
    return g;
}

GridGeometry GridGeometry::window(glm::dvec3 lo, glm::dvec3 hi, int x_multiple) const {
    GridGeometry w = *this;
    const double size[3] = {double(cell), double(cell), double(cell_z())};
    const int first[3] = {i0, j0, k0}, count[3] = {nx, ny, nz};
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
        const double o = double(origin[a]);
        const double f = std::floor((lo[a] - o) / size[a]), t = std::floor((hi[a] - o) / size[a]);
        // (Within int: the box is clipped to this grid's cells before the conversion.)
        from[a] = int(std::clamp(f, double(first[a]), double(first[a] + count[a] - 1)));
        to[a] = int(std::clamp(t, double(from[a]), double(first[a] + count[a] - 1)));
    }
    // (Counted from this grid's first x-cell, so that a window of a window keeps it.)
    from[0] = first[0] + (from[0] - first[0]) / x_multiple * x_multiple;
    w.i0 = from[0], w.j0 = from[1], w.k0 = from[2];
    w.nx = to[0] - from[0] + 1, w.ny = to[1] - from[1] + 1, w.nz = to[2] - from[2] + 1;
    return w;
}

// Sets up to this size take the small-set sort.
constexpr size_t kSmallSet = 2048;

// The stable order by cell of a small set, on one thread, counting over the occupied cells
// [span.lo, span.hi] only: plan.keys, new_to_old and removed; plan.cursor[c - span.lo] holds
// the end of cell c afterwards.
KeySpan order_small_set(const GridGeometry& grid, const ParticleFloats& x, const ParticleFloats& y,
                        const ParticleFloats& z, SortPlan& plan, const SimdChoice& simd) {
    const size_t n = x.size();
    plan.keys.resize(n);
    const KeySpan span =
        assign_cell_keys(grid, x.data(), y.data(), z.data(), 0, n, plan.keys.data(), simd);
    const uint32_t k_min = span.lo, kept = span.kept;
    const size_t extent = kept ? size_t(span.hi - k_min) + 1 : 0;
    plan.cursor.resize(std::max(plan.cursor.size(), extent));
    uint32_t* count = plan.cursor.data();
    std::fill(count, count + extent, 0u);
    for (size_t i = 0; i < n; ++i)
        if (plan.keys[i] != kOutsideKey) ++count[plan.keys[i] - k_min];
    uint32_t at = 0;
    for (size_t c = 0; c < extent; ++c) {
        const uint32_t share = count[c];
        count[c] = at;  // now the cell's insertion point
        at += share;
    }
    plan.new_to_old.resize(kept);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t k = plan.keys[i];
        if (k != kOutsideKey) plan.new_to_old[count[k - k_min]++] = uint32_t(i);
    }
    plan.removed = n - kept;
    return span;
}

namespace {

// Writes ranges.start over the cells of `grid`: `start_of(c)` for the cells in (lo, hi],
// `below` up to lo and `total` from hi on, rewriting only what the last such call left
// otherwise.
template <class StartOf>
void write_window_ranges(const GridGeometry& grid, uint32_t lo, uint32_t hi, uint32_t below,
                         uint32_t total, CellRanges& ranges, StartOf&& start_of) {
    const size_t cells = grid.cell_count();
    // What this call must write: all of it the first time or when the values outside the
    // window changed, else the union of the last window and this one.
    uint32_t from = 0, to = uint32_t(cells);
    if (ranges.window && ranges.start.size() == cells + 1 && ranges.total == total &&
        ranges.below == below)
        from = std::min(lo, ranges.lo), to = std::max(hi, ranges.hi);
    ranges.start.resize(cells + 1);
    uint32_t* start = ranges.start.data();
    std::fill(start + from, start + std::max(from, std::min(lo, to)) + 1, below);
    for (uint32_t c = lo + 1; c <= hi; ++c) start[c] = start_of(c);
    if (hi < to) std::fill(start + std::max(hi, from) + 1, start + to + 1, total);
    start[cells] = total;
    ranges.window = true, ranges.lo = lo, ranges.hi = hi, ranges.total = total;
    ranges.below = below;
}

// plan_cell_sort for a small set, on one thread: the counts over the occupied cells
// [k_min, k_max] only, and the ranges rewritten only between the last window and this one.
void plan_small_sort(const GridGeometry& grid, const ParticleFloats& x, const ParticleFloats& y,
                     const ParticleFloats& z, SortPlan& plan, CellRanges& ranges,
                     const SimdChoice& simd) {
    const KeySpan span = order_small_set(grid, x, y, z, plan, simd);
    // The window of cells whose start is neither 0 nor the total: (k_min, k_max]. Empty set:
    // all 0.
    const uint32_t lo = span.kept ? span.lo : 0, hi = span.kept ? span.hi + 1 : 0;
    const uint32_t* end_of = plan.cursor.data();  // of cell lo + c, after the scatter
    write_window_ranges(grid, lo, hi, 0, span.kept, ranges,
                        [&](uint32_t c) { return end_of[c - 1 - lo]; });
}

}  // namespace

void plan_cell_sort(const GridGeometry& grid, const ParticleFloats& x, const ParticleFloats& y,
                    const ParticleFloats& z, SortPlan& plan, CellRanges& ranges,
                    const SimdChoice& simd) {
    if (x.size() <= kSmallSet) return plan_small_sort(grid, x, y, z, plan, ranges, simd);
    const size_t n = x.size();
    const size_t cells = grid.cell_count();
    // Outside the last window the starts still hold 0 before it and its total after it
    // (CellRanges::window): only what lies between that and the new window is rewritten.
    const bool had_window = ranges.window && ranges.start.size() == cells + 1 && ranges.below == 0;
    const uint32_t last_lo = ranges.lo, last_hi = ranges.hi, last_total = ranges.total;
    plan.keys.resize(n);
    ranges.start.resize(cells + 1);
    // Sets of a few thousand on one thread: the team costs more than it saves.
    const int threads = n >= 8192 ? omp_get_max_threads() : 1;
    plan.cursor.resize(cells);
    plan.migrants.resize(n);
    // Per thread, a cache line apart: its particles' smallest and largest key, how many of
    // them are inside, the key its cells begin at, how many particles its cells receive, and
    // how many of its particles go to other threads' cells.
    constexpr size_t kSpanStride = 64 / sizeof(uint32_t);
    enum : size_t { kLo, kHi, kKept, kFirstKey, kReceived, kMigrants };
    plan.key_spans.resize(size_t(threads) * kSpanStride);
    uint32_t* spans = plan.key_spans.data();
    uint32_t* start = ranges.start.data();
    uint32_t* count = plan.cursor.data();
    const uint32_t* keys = plan.keys.data();
    uint32_t* migrants = plan.migrants.data();
    uint32_t k_lo = 0, k_hi = 0;  // the occupied window of cells [k_lo, k_hi)
    uint32_t kept = 0;
    // One parallel region: the barriers order the phases, the thread count is fixed inside.
#pragma omp parallel num_threads(threads)
    {
        const size_t team = size_t(omp_get_num_threads());
        const size_t t = size_t(omp_get_thread_num());
        uint32_t* mine = spans + t * kSpanStride;
        // This thread's share of the particles: cell-sorted by the last sort, so their new
        // keys mostly lie in one run of cells, which this thread takes.
        const size_t begin = n * t / team, end = n * (t + 1) / team;
        const KeySpan span = assign_cell_keys(grid, x.data(), y.data(), z.data(), begin, end,
                                              plan.keys.data(), simd);
        mine[kLo] = span.lo, mine[kHi] = span.hi, mine[kKept] = span.kept;
        mine[kFirstKey] = begin < end ? keys[begin] : kOutsideKey;
#pragma omp barrier
        // Every thread works out the same window and the same split of it: thread u's cells
        // are [split(u), split(u + 1)), from the key of its first particle (kept in order
        // and inside the window, so any keys give a valid split).
        uint32_t a = kOutsideKey, b = 0, total = 0;
        for (size_t u = 0; u < team; ++u) {
            const uint32_t* theirs = spans + u * kSpanStride;
            a = std::min(a, theirs[kLo]), b = std::max(b, theirs[kHi]);
            total += theirs[kKept];
        }
        const uint32_t lo = total ? a : 0, hi = total ? b + 1 : 0;
        auto split = [&](size_t u) {
            uint32_t at = lo;
            for (size_t v = 1; v <= u && v < team; ++v) {
                const uint32_t first = spans[v * kSpanStride + kFirstKey];
                if (first != kOutsideKey) at = std::max(at, std::min(first, hi));
            }
            return u >= team ? hi : at;
        };
        const uint32_t my_lo = split(t), my_hi = split(t + 1);
        if (t == 0) {
            k_lo = lo, k_hi = hi, kept = total;
            plan.new_to_old.resize(total);
        }
        // Counts of this thread's particles in its own cells; the others are noted for the
        // threads whose cells they went to (their old indices, in order).
        std::fill(count + my_lo, count + my_hi, 0u);
        uint32_t* my_migrants = migrants + begin;
        uint32_t moved = 0;
        for (size_t i = begin; i < end; ++i) {
            const uint32_t k = keys[i];
            if (k >= my_lo && k < my_hi)
                ++count[k];
            else if (k != kOutsideKey)
                my_migrants[moved++] = uint32_t(i);
        }
        mine[kMigrants] = moved;
#pragma omp barrier
        // And the other threads' particles that came into this thread's cells.
        auto for_each_arrival = [&](size_t u, auto&& f) {
            const uint32_t* theirs = migrants + n * u / team;
            const uint32_t m = spans[u * kSpanStride + kMigrants];
            for (uint32_t q = 0; q < m; ++q) {
                const uint32_t i = theirs[q];
                const uint32_t k = keys[i];
                if (k >= my_lo && k < my_hi) f(i, k);
            }
        };
        for (size_t u = 0; u < team; ++u)
            if (u != t) for_each_arrival(u, [&](uint32_t, uint32_t k) { ++count[k]; });
        uint32_t received = 0;
        for (uint32_t c = my_lo; c < my_hi; ++c) received += count[c];
        mine[kReceived] = received;
#pragma omp barrier
        // This thread's cells begin after the earlier threads' cells' particles. Their starts,
        // and each cell's insertion point.
        uint32_t at = 0;
        for (size_t u = 0; u < t; ++u) at += spans[u * kSpanStride + kReceived];
        for (uint32_t c = my_lo; c < my_hi; ++c) {
            const uint32_t share = count[c];
            count[c] = at;
            at += share;
            start[c + 1] = at;
        }
        // Before the window every start is 0, after it every start is the total: of these,
        // only the cells the last window left otherwise, shared out among the threads.
        auto fill_share = [&](size_t from, size_t to, uint32_t value) {
            if (to <= from) return;
            const size_t len = to - from;
            std::fill(start + from + len * t / team, start + from + len * (t + 1) / team, value);
        };
        const bool keep_outside = had_window && last_total == total;
        fill_share(keep_outside ? size_t(last_lo) + 1 : 0, size_t(lo) + 1, 0u);
        fill_share(size_t(hi) + 1, keep_outside ? size_t(last_hi) : cells + 1, total);
        // The scatter in old index order, so each cell's particles keep theirs (a stable
        // sort): arrivals from threads before this one, its own, arrivals from those after.
        auto place = [&](uint32_t i, uint32_t k) { plan.new_to_old[count[k]++] = i; };
        for (size_t u = 0; u < t; ++u) for_each_arrival(u, place);
        for (size_t i = begin; i < end; ++i) {
            const uint32_t k = keys[i];
            if (k >= my_lo && k < my_hi) place(uint32_t(i), k);
        }
        for (size_t u = t + 1; u < team; ++u) for_each_arrival(u, place);
    }
    ranges.window = true, ranges.lo = k_lo, ranges.hi = k_hi, ranges.total = kept;
    ranges.below = 0;
    plan.removed = n - kept;
}

void plan_sorted_window_ranges(const GridGeometry& whole, const GridGeometry& window,
                               const std::vector<uint32_t>& whole_keys, CellRanges& ranges) {
    // The window's cells in key order lie in the whole grid in key order (the window is a box
    // of its cells, keyed alike): walking both, start[c] counts the particles whose whole
    // grid's keys lie below that of the window's cell c. Between the window's first and last
    // occupied cells that is every start; before the first it is the first's start and after
    // the last its end, so that a run in the window holds the particles of its cells only.
    auto whole_key = [&](uint32_t c) {
        const uint32_t nz = uint32_t(window.nz), ny = uint32_t(window.ny);
        return whole.key(window.i0 - whole.i0 + int(c / nz / ny),
                         window.j0 - whole.j0 + int(c / nz % ny),
                         window.k0 - whole.k0 + int(c % nz));
    };
    const size_t n = whole_keys.size();
    uint32_t lo = 0, hi = 0;
    bool any = false;
    for (size_t p = 0; p < n; ++p) {
        const uint32_t g = whole_keys[p], nz = uint32_t(whole.nz), ny = uint32_t(whole.ny);
        const int i = int(g / nz / ny) + whole.i0 - window.i0,
                  j = int(g / nz % ny) + whole.j0 - window.j0,
                  k = int(g % nz) + whole.k0 - window.k0;
        if (i < 0 || j < 0 || k < 0 || i >= window.nx || j >= window.ny || k >= window.nz) continue;
        const uint32_t c = window.key(i, j, k);
        lo = any ? std::min(lo, c) : c, hi = any ? std::max(hi, c + 1) : c + 1;
        any = true;
    }
    // (The keys are sorted: the counts are where each key would go, and the cells of (lo, hi]
    // are walked in order.)
    auto count_below = [&](uint32_t c) {
        return uint32_t(std::lower_bound(whole_keys.begin(), whole_keys.end(), whole_key(c)) -
                        whole_keys.begin());
    };
    const uint32_t below = any ? count_below(lo) : 0, after = any ? count_below(hi) : 0;
    // (Ranges drawn over the whole grid before: its cells' worth of memory goes.)
    if (ranges.start.capacity() > 2 * (window.cell_count() + 1)) {
        ranges.start.clear(), ranges.start.shrink_to_fit();
        ranges.window = false;
    }
    size_t at = below;
    write_window_ranges(window, lo, hi, below, after, ranges, [&](uint32_t c) {
        const uint32_t g = whole_key(c);
        while (at < n && whole_keys[at] < g) ++at;
        return uint32_t(at);
    });
}

}  // namespace buoy
