// Neighbour search on the uniform grid = brute force O(n^2), exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include <omp.h>
#include <glm/vec3.hpp>

#include "sph/cell_keys.hpp"
#include "sph/grid.hpp"
#include "sph/simd/particle_blocks.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {
namespace {

struct Cloud {
    ParticleFloats x, y, z;
    void add(float a, float b, float c) { x.push_back(a), y.push_back(b), z.push_back(c); }
};

bool inside_domain(const GridGeometry& g, float x, float y, float z) {
    uint32_t key;
    return g.key_of(x, y, z, key);
}

// For each particle kept by the sort (by original index): the original indices of the
// neighbours within h, from the grid and from brute force; they must be identical.
void expect_same_as_brute_force(const Cloud& c, const GridGeometry& g, float h,
                                size_t expected_removed) {
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
    EXPECT_EQ(plan.removed, expected_removed);
    ParticleFloats sx, sy, sz;
    gather(plan.new_to_old, gather_pair(c.x, sx), gather_pair(c.y, sy), gather_pair(c.z, sz));
    ASSERT_EQ(cells.start.back(), sx.size());

    const float h2 = h * h;
    for (size_t i = 0; i < sx.size(); ++i) {
        std::set<uint32_t> from_grid;
        for_each_neighbour_run(g, cells, sx[i], sy[i], sz[i], [&](uint32_t begin, uint32_t end) {
            for (uint32_t j = begin; j < end; ++j) {
                const float dx = sx[i] - sx[j], dy = sy[i] - sy[j], dz = sz[i] - sz[j];
                if (dx * dx + dy * dy + dz * dz < h2) from_grid.insert(plan.new_to_old[j]);
            }
        });
        std::set<uint32_t> brute;
        const uint32_t oi = plan.new_to_old[i];
        for (uint32_t j = 0; j < c.x.size(); ++j) {
            if (!inside_domain(g, c.x[j], c.y[j], c.z[j])) continue;
            const float dx = c.x[oi] - c.x[j], dy = c.y[oi] - c.y[j], dz = c.z[oi] - c.z[j];
            if (dx * dx + dy * dy + dz * dz < h2) brute.insert(j);
        }
        ASSERT_EQ(from_grid, brute) << "particle " << oi;
    }
}

TEST(Grid, RandomParticlesMatchBruteForce) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Cloud c;
    for (int i = 0; i < 3000; ++i) c.add(u(rng), u(rng), 0.5f * u(rng));
    const float h = 0.07f;
    // z_split 2 is the solver's grid; 3 cuts the columns into thinner z-cells still.
    for (int z_split : {1, 2, 3}) {
        SCOPED_TRACE(z_split);
        expect_same_as_brute_force(c, GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, h, z_split),
                                   h, 0);
    }
}

// Particles on a lattice of spacing s with h = 2 s, as the solver sees them (many exactly on
// cell faces), and an origin away from 0, where positions round more coarsely.
TEST(Grid, LatticeParticlesMatchBruteForce) {
    Cloud c;
    const float s = 0.0165f;
    const glm::vec3 o(-3.1f, 2.0f, 7.3f);
    for (int i = 0; i < 18; ++i)
        for (int j = 0; j < 12; ++j)
            for (int k = 0; k < 10; ++k)
                c.add(o.x + s * (float(i) + 0.5f), o.y + s * float(j), o.z + s * (float(k) + 0.5f));
    const float h = 2.0f * s;
    expect_same_as_brute_force(c, GridGeometry::covering(o, o + glm::vec3(0.4f, 0.4f, 0.3f), h, 2),
                               h, 0);
}

// The sort's result, from its definition: the kept particles in key order, ties in index
// order, and start[c] the number of kept particles with a key below c.
void expect_stable_key_order(const GridGeometry& g, const Cloud& c, const SortPlan& plan,
                             const CellRanges& cells) {
    std::vector<std::pair<uint32_t, uint32_t>> keyed;
    for (uint32_t i = 0; i < c.x.size(); ++i) {
        uint32_t k;
        if (g.key_of(c.x[i], c.y[i], c.z[i], k)) keyed.push_back({k, i});
    }
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ASSERT_EQ(plan.new_to_old.size(), keyed.size());
    for (size_t i = 0; i < keyed.size(); ++i) ASSERT_EQ(plan.new_to_old[i], keyed[i].second);
    ASSERT_EQ(cells.start.size(), g.cell_count() + 1);
    size_t below = 0;
    for (size_t cell = 0; cell <= g.cell_count(); ++cell) {
        while (below < keyed.size() && keyed[below].first < cell) ++below;
        ASSERT_EQ(cells.start[cell], below) << "cell " << cell;
    }
    EXPECT_EQ(plan.removed, c.x.size() - keyed.size());
}

// A body's few hundred particles, sorted step after step as the body moves, partly leaves the
// domain and comes back: the small-set sort rewrites only the cells between its last extent
// and its new one, and must still give the full result every time.
TEST(Grid, SmallSetsMovingThroughTheGridSortExactly) {
    std::mt19937 rng(13);
    std::normal_distribution<float> n(0.0f, 0.04f);
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    std::vector<glm::vec3> offsets;
    for (int i = 0; i < 300; ++i) offsets.push_back({n(rng), n(rng), n(rng)});
    SortPlan plan;
    CellRanges cells;
    for (int step = 0; step <= 60; ++step) {
        // Across the tank and out through the x = 1 face (some particles lost), then back.
        const float t = float(step) / 60.0f;
        const glm::vec3 centre(0.2f + 1.0f * std::sin(3.1f * t), 0.3f + 0.4f * t, 0.25f);
        Cloud c;
        for (const glm::vec3& o : offsets) c.add(centre.x + o.x, centre.y + o.y, centre.z + o.z);
        plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
        SCOPED_TRACE(step);
        expect_stable_key_order(g, c, plan, cells);
    }
    // All outside, then none.
    Cloud away, empty;
    for (int i = 0; i < 10; ++i) away.add(5.0f, 5.0f, 5.0f);
    plan_cell_sort(g, away.x, away.y, away.z, plan, cells, SimdChoice::best());
    expect_stable_key_order(g, away, plan, cells);
    plan_cell_sort(g, empty.x, empty.y, empty.z, plan, cells, SimdChoice::best());
    expect_stable_key_order(g, empty, plan, cells);
    // A large set after the small ones, and a small one after it.
    Cloud big;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 5000; ++i) big.add(u(rng), u(rng), 0.5f * u(rng));
    plan_cell_sort(g, big.x, big.y, big.z, plan, cells, SimdChoice::best());
    expect_stable_key_order(g, big, plan, cells);
    Cloud small;
    for (int i = 0; i < 100; ++i) small.add(big.x[size_t(i)], big.y[size_t(i)], big.z[size_t(i)]);
    plan_cell_sort(g, small.x, small.y, small.z, plan, cells, SimdChoice::best());
    expect_stable_key_order(g, small, plan, cells);
}

// The large-set sort counts only the cells between the smallest and the largest key it
// meets: sets of 10,000 (sorted by a team of threads) filling a slab at the start of the
// grid, one in its middle, all of it, none of it (all outside), and one cell, one after the
// other into the same ranges, each checked against the sort's definition.
TEST(Grid, LargeSetsSortExactlyWhateverPartOfTheGridTheyFill) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    const float boxes[5][6] = {
        {0.0f, 0.0f, 0.0f, 0.3f, 0.6f, 0.5f},       // the dam of a dam break
        {0.4f, 0.2f, 0.1f, 0.6f, 0.9f, 0.3f},       // a block in the middle
        {-0.1f, -0.1f, -0.1f, 1.1f, 1.1f, 0.6f},    // all of it, some outside
        {2.0f, 2.0f, 2.0f, 3.0f, 3.0f, 3.0f},       // all outside
        {0.51f, 0.51f, 0.26f, 0.52f, 0.52f, 0.27f}  // one cell
    };
    SortPlan plan;
    CellRanges cells;
    for (const auto& b : boxes) {
        Cloud c;
        for (int i = 0; i < 10000; ++i)
            c.add(b[0] + (b[3] - b[0]) * u(rng), b[1] + (b[4] - b[1]) * u(rng),
                  b[2] + (b[5] - b[2]) * u(rng));
        plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
        SCOPED_TRACE(b[0]);
        expect_stable_key_order(g, c, plan, cells);
    }
}

// One set of ranges sorted into again and again, as a fluid's are step after step: large sets
// that move, grow, shrink and partly leave the domain, and small ones between them with the
// same number of particles inside (so that each sort may keep the starts outside the last
// one's window). Each sort's ranges must be the full result, on 1, 2 and 3 threads.
TEST(Grid, RangesSortedIntoAgainKeepOnlyWhatStillHolds) {
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    // (centre x, spread, particles, particles placed outside the domain)
    const float sets[][4] = {
        {0.15f, 0.1f, 9000, 0},    {0.2f, 0.1f, 9000, 0},   {0.7f, 0.2f, 9000, 0},
        {0.5f, 0.05f, 3000, 1000}, {0.9f, 0.05f, 2000, 0},  {0.1f, 0.05f, 3000, 1000},
        {0.95f, 0.04f, 9000, 0},   {0.05f, 0.04f, 9000, 0}, {0.5f, 0.45f, 12000, 3000}};
    const int threads_before = omp_get_max_threads();
    for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        std::mt19937 rng(23);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        SortPlan plan;
        CellRanges cells;
        for (const auto& s : sets) {
            Cloud c;
            const int count = int(s[2]), outside = int(s[3]);
            for (int i = 0; i < count; ++i) {
                const float lift = i < outside ? 2.0f : 0.0f;  // above the grid's top
                c.add(s[0] + s[1] * u(rng), 0.5f + 0.4f * u(rng) + lift, 0.25f + 0.2f * u(rng));
            }
            plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
            SCOPED_TRACE(testing::Message() << threads << " threads, set at x = " << s[0]);
            expect_stable_key_order(g, c, plan, cells);
        }
    }
    omp_set_num_threads(threads_before);
}

// The sort's keys come from vectors of the widest kind the CPU has: on every target, the
// key of each point is key_of's, and outside the domain (beyond any face, exactly on the upper
// faces, NaN, infinite) kOutsideKey; the span is that of the keys inside, and so for the
// lanes that do not fill a vector (each range's start and length vary).
TEST(Grid, CellKeysAreKeyOfsOnEverySimdTarget) {
    const auto g = GridGeometry::covering({-0.1f, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(-0.3f, 1.3f);
    Cloud c;
    for (int i = 0; i < 997; ++i) c.add(u(rng), u(rng), 0.5f * u(rng));
    const float nan = std::numeric_limits<float>::quiet_NaN(),
                inf = std::numeric_limits<float>::infinity();
    const glm::vec3 top = g.upper();
    for (const glm::vec3 p :
         {glm::vec3(-0.1f, 0, 0), glm::vec3(top.x, 0.5f, 0.2f), glm::vec3(0.5f, top.y, 0.2f),
          glm::vec3(0.5f, 0.5f, top.z), glm::vec3(nan, 0.5f, 0.2f), glm::vec3(0.5f, nan, 0.2f),
          glm::vec3(inf, 0.5f, 0.2f), glm::vec3(0.5f, -inf, 0.2f),
          glm::vec3(std::nextafter(top.x, 0.0f), 0.999f, 0.499f)})
        for (int copies = 0; copies < 3; ++copies) c.add(p.x, p.y, p.z);
    const std::vector<int64_t> targets = simd_targets();
    ASSERT_FALSE(targets.empty());
    for (int64_t target : targets) {
        SCOPED_TRACE(simd_target_name(target));
        const SimdChoice simd = SimdChoice::on_target(target);
        for (const auto& [begin, end] : {std::pair<size_t, size_t>{0, c.x.size()},
                                         {3, 40},
                                         {7, 8},
                                         {980, c.x.size()},
                                         {5, 5}}) {
            std::vector<uint32_t> keys(c.x.size(), 12345u);
            const KeySpan span = assign_cell_keys(g, c.x.data(), c.y.data(), c.z.data(), begin, end,
                                                  keys.data(), simd);
            uint32_t lo = kOutsideKey, hi = 0, kept = 0;
            for (size_t i = begin; i < end; ++i) {
                uint32_t k = kOutsideKey;
                if (g.key_of(c.x[i], c.y[i], c.z[i], k))
                    lo = std::min(lo, k), hi = std::max(hi, k), ++kept;
                ASSERT_EQ(keys[i], k)
                    << "point " << i << " (" << c.x[i] << ", " << c.y[i] << ", " << c.z[i] << ")";
            }
            for (size_t i = 0; i < c.x.size(); ++i) {
                if (i < begin || i >= end) {
                    ASSERT_EQ(keys[i], 12345u) << "written outside";
                }
            }
            EXPECT_EQ(span.kept, kept);
            EXPECT_EQ(span.lo, lo);
            EXPECT_EQ(span.hi, kept ? hi : 0u);
        }
    }
}

// A window of a grid (a split world's part holds one): a point's cell in the window is its
// cell in the whole grid, moved by the window's first cell, on every SIMD target, points on
// the window's faces and outside it included; the window covers the box asked for, its first
// x-column a multiple of the cycle asked for.
TEST(Grid, WindowsFindTheWholeGridsCells) {
    const auto whole = GridGeometry::covering({-0.1f, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    const GridGeometry w = whole.window({0.23, 0.31, 0.1}, {0.61, 0.77, 0.33}, 6);
    EXPECT_EQ(w.i0 % 6, 0);
    EXPECT_LE(w.lower().x, 0.23f);
    EXPECT_LE(w.lower().y, 0.31f);
    EXPECT_GE(w.upper().x, 0.61f);
    EXPECT_GE(w.upper().z, 0.33f);
    EXPECT_LT(w.cell_count(), whole.cell_count() / 4);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    Cloud c;
    for (int i = 0; i < 2000; ++i) c.add(u(rng), u(rng), 0.5f * u(rng));
    const glm::vec3 lo = w.lower(), hi = w.upper();
    for (const glm::vec3 p : {lo, hi, glm::vec3(std::nextafter(hi.x, 0.0f), lo.y, lo.z),
                              glm::vec3(std::nextafter(lo.x, 0.0f), lo.y, lo.z)})
        c.add(p.x, p.y, p.z);
    size_t inside = 0;
    for (size_t i = 0; i < c.x.size(); ++i) {
        uint32_t wk = 0, gk = 0;
        const bool in_window = w.key_of(c.x[i], c.y[i], c.z[i], wk);
        const bool in_whole = whole.key_of(c.x[i], c.y[i], c.z[i], gk);
        const CellCoords q = query_cell(w, c.x[i], c.y[i], c.z[i]);
        if (!in_window) continue;
        ++inside;
        ASSERT_TRUE(in_whole);
        const uint32_t nz = uint32_t(whole.nz), ny = uint32_t(whole.ny);
        EXPECT_EQ(int(gk / nz / ny), w.i0 + q.i) << "point " << i;
        EXPECT_EQ(int(gk / nz % ny), w.j0 + q.j) << "point " << i;
        EXPECT_EQ(int(gk % nz), w.k0 + q.k) << "point " << i;
        EXPECT_EQ(wk, w.key(q.i, q.j, q.k));
    }
    EXPECT_GT(inside, 50u);
    for (int64_t target : simd_targets()) {
        SCOPED_TRACE(simd_target_name(target));
        std::vector<uint32_t> keys(c.x.size());
        assign_cell_keys(w, c.x.data(), c.y.data(), c.z.data(), 0, c.x.size(), keys.data(),
                         SimdChoice::on_target(target));
        for (size_t i = 0; i < c.x.size(); ++i) {
            uint32_t k = kOutsideKey;
            w.key_of(c.x[i], c.y[i], c.z[i], k);
            ASSERT_EQ(keys[i], k) << "point " << i;
        }
    }
}

// A set sorted on the whole grid, its ranges drawn over a window: a query well inside the
// window finds the runs that the whole grid's ranges give, at the same places.
TEST(Grid, WindowRangesOfAWholeGridsSetMatchItsRuns) {
    const auto whole = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    const GridGeometry w = whole.window({0.3, 0.2, 0.1}, {0.7, 0.8, 0.4}, 6);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (const float spread : {1.0f, 0.1f}) {  // a set all over the grid, and a small one
        Cloud c;
        for (int i = 0; i < 3000; ++i)
            c.add(0.5f + spread * (u(rng) - 0.5f), 0.5f + spread * (u(rng) - 0.5f),
                  0.25f + 0.5f * spread * (u(rng) - 0.5f));
        SortPlan plan;
        CellRanges whole_cells, window_cells;
        plan_cell_sort(whole, c.x, c.y, c.z, plan, whole_cells, SimdChoice::best());
        std::vector<uint32_t> keys(plan.new_to_old.size());
        for (size_t i = 0; i < keys.size(); ++i) keys[i] = plan.keys[plan.new_to_old[i]];
        for (int pass = 0; pass < 2; ++pass) {  // again: only the changed cells rewritten
            plan_sorted_window_ranges(whole, w, keys, window_cells);
            for (int q = 0; q < 400; ++q) {
                // Two cells in from the window's faces along x and y, three z-cells along z.
                const float px =
                    w.lower().x + 2.0f * w.cell + u(rng) * (float(w.nx) - 4.0f) * w.cell;
                const float py =
                    w.lower().y + 2.0f * w.cell + u(rng) * (float(w.ny) - 4.0f) * w.cell;
                const float pz =
                    w.lower().z + 3.0f * w.cell_z() + u(rng) * (float(w.nz) - 6.0f) * w.cell_z();
                const NeighbourRuns a = neighbour_runs(whole, whole_cells, px, py, pz);
                const NeighbourRuns b = neighbour_runs(w, window_cells, px, py, pz);
                ASSERT_EQ(a.count, b.count) << "query " << q;
                for (int r = 0; r < a.count; ++r) {
                    EXPECT_EQ(a.begin[r], b.begin[r]);
                    EXPECT_EQ(a.end[r], b.end[r]);
                }
            }
        }
    }
}

// A fluid's set as the solver sorts it: in the order of the last sort, each particle moved by
// up to a third of a cell, so that nearly all of each thread's share lands in the run of cells
// it takes and a few hundred particles go to another thread's (also some leave the domain and
// one thread's first particle lands far from its share). On 1 to 4 threads the order and the
// ranges must be the serial stable sort's.
TEST(Grid, NearlySortedSetsHandTheirFewMovedParticlesToTheRightThread) {
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.05f, 2);
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), jitter(-0.017f, 0.017f);
    Cloud first;
    for (int i = 0; i < 20000; ++i) first.add(0.6f * u(rng), 0.8f * u(rng), 0.5f * u(rng));
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(g, first.x, first.y, first.z, plan, cells, SimdChoice::best());
    Cloud sorted;
    gather(plan.new_to_old, gather_pair(first.x, sorted.x), gather_pair(first.y, sorted.y),
           gather_pair(first.z, sorted.z));
    Cloud moved = sorted;
    for (size_t i = 0; i < moved.x.size(); ++i)
        moved.x[i] += jitter(rng), moved.y[i] += jitter(rng), moved.z[i] += jitter(rng);
    moved.y[0] = 2.0f;                     // out of the top
    moved.x[moved.x.size() / 2] = 0.99f;   // a share's first particle, far away
    moved.x[moved.x.size() / 3] = 0.001f;  // another, at the very start
    const int threads_before = omp_get_max_threads();
    for (int threads : {1, 2, 3, 4}) {
        omp_set_num_threads(threads);
        SortPlan again;
        CellRanges ranges;
        plan_cell_sort(g, moved.x, moved.y, moved.z, again, ranges, SimdChoice::best());
        SCOPED_TRACE(testing::Message() << threads << " threads");
        expect_stable_key_order(g, moved, again, ranges);
    }
    omp_set_num_threads(threads_before);
}

// A small set (a body's particles) answers queries from anywhere in the grid: from points far
// from it (its sort's key window rules their runs out at once), near it and inside it, the
// neighbours within h are those of brute force.
TEST(Grid, QueriesAroundASmallSetMatchBruteForce) {
    std::mt19937 rng(19);
    std::normal_distribution<float> n(0.0f, 0.03f);
    const float h = 0.05f;
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, h, 2);
    Cloud c;
    for (int i = 0; i < 400; ++i) c.add(0.55f + n(rng), 0.4f + n(rng), 0.25f + n(rng));
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
    ASSERT_TRUE(cells.window);  // the small-set sort
    ParticleFloats sx, sy, sz;
    gather(plan.new_to_old, gather_pair(c.x, sx), gather_pair(c.y, sy), gather_pair(c.z, sz));
    size_t queries_with_neighbours = 0;
    for (float qx = 0.01f; qx < 1.0f; qx += 0.023f)
        for (float qy = 0.01f; qy < 1.0f; qy += 0.031f)
            for (float qz = 0.01f; qz < 0.5f; qz += 0.037f) {
                std::set<uint32_t> from_grid, brute;
                for_each_neighbour_run(g, cells, qx, qy, qz, [&](uint32_t begin, uint32_t end) {
                    for (uint32_t j = begin; j < end; ++j) {
                        const float dx = qx - sx[j], dy = qy - sy[j], dz = qz - sz[j];
                        if (dx * dx + dy * dy + dz * dz < h * h) from_grid.insert(j);
                    }
                });
                for (uint32_t j = 0; j < sx.size(); ++j) {
                    const float dx = qx - sx[j], dy = qy - sy[j], dz = qz - sz[j];
                    if (dx * dx + dy * dy + dz * dz < h * h) brute.insert(j);
                }
                ASSERT_EQ(from_grid, brute) << qx << " " << qy << " " << qz;
                queries_with_neighbours += brute.empty() ? 0 : 1;
            }
    EXPECT_GT(queries_with_neighbours, 50u);  // the blob was reached
}

TEST(Grid, ClusteredParticlesMatchBruteForce) {
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0.0f, 0.02f);
    Cloud c;
    const float centres[3][3] = {{0.2f, 0.2f, 0.2f}, {0.5f, 0.8f, 0.25f}, {0.93f, 0.05f, 0.45f}};
    for (int i = 0; i < 3000; ++i) {
        const float* ctr = centres[i % 3];
        c.add(std::clamp(ctr[0] + n(rng), 0.0f, 0.999f), std::clamp(ctr[1] + n(rng), 0.0f, 0.999f),
              std::clamp(ctr[2] + n(rng), 0.0f, 0.499f));
    }
    // Exact duplicates too: zero distance is a neighbour.
    for (int i = 0; i < 50; ++i) c.add(c.x[size_t(i)], c.y[size_t(i)], c.z[size_t(i)]);
    const float h = 0.05f;
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, h);
    expect_same_as_brute_force(c, g, h, 0);
}

TEST(Grid, ParticlesOutsideTheDomainAreRemovedAndCounted) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-0.3f, 1.3f);
    Cloud c;
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 1}, 0.08f);
    size_t outside = 0;
    for (int i = 0; i < 3000; ++i) {
        const float x = u(rng), y = u(rng), z = u(rng);
        c.add(x, y, z);
        outside += inside_domain(g, x, y, z) ? 0 : 1;
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    c.add(nan, 0.5f, 0.5f), c.add(0.5f, inf, 0.5f), c.add(0.5f, 0.5f, -inf), c.add(1e30f, 0, 0);
    outside += 4;
    ASSERT_GT(outside, 1000u);
    expect_same_as_brute_force(c, g, 0.08f, outside);
}

TEST(Grid, QueriesOutsideTheGridAreClampedSafely) {
    Cloud c;
    c.add(0.01f, 0.01f, 0.01f);
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 1}, 0.1f);
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
    int visited = 0;
    for_each_neighbour_run(g, cells, -5.0f, -5.0f, -5.0f,
                           [&](uint32_t b, uint32_t e) { visited += int(e - b); });
    EXPECT_EQ(visited, 1);  // clamped to the corner cell, which holds the particle
    for_each_neighbour_run(g, cells, std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.5f,
                           [&](uint32_t b, uint32_t e) { visited += int(e - b); });
}

// same_cell_count groups consecutive sorted particles whose neighbour runs are identical, and
// stops at the first one whose query cell differs; every particle ends up in one group.
TEST(Grid, SameCellGroupsShareTheirNeighbourRuns) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Cloud c;
    for (int i = 0; i < 4000; ++i) c.add(u(rng), u(rng), 0.5f * u(rng));
    const auto g = GridGeometry::covering({0, 0, 0}, {1, 1, 0.5f}, 0.08f, 2);
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(g, c.x, c.y, c.z, plan, cells, SimdChoice::best());
    ParticleFloats sx, sy, sz;
    gather(plan.new_to_old, gather_pair(c.x, sx), gather_pair(c.y, sy), gather_pair(c.z, sz));
    auto runs_equal = [](const NeighbourRuns& a, const NeighbourRuns& b) {
        if (a.count != b.count) return false;
        for (int r = 0; r < a.count; ++r)
            if (a.begin[r] != b.begin[r] || a.end[r] != b.end[r]) return false;
        return true;
    };
    size_t covered = 0, grouped = 0;
    for (size_t i = 0; i < sx.size();) {
        const size_t n = same_cell_count(g, sx.data(), sy.data(), sz.data(), i, sx.size());
        ASSERT_GE(n, 1u);
        const NeighbourRuns first = neighbour_runs(g, cells, sx[i], sy[i], sz[i]);
        for (size_t q = 1; q < n; ++q)
            ASSERT_TRUE(
                runs_equal(first, neighbour_runs(g, cells, sx[i + q], sy[i + q], sz[i + q])))
                << "particle " << i + q;
        if (i + n < sx.size()) {
            ASSERT_FALSE(query_cell(g, sx[i], sy[i], sz[i]) ==
                         query_cell(g, sx[i + n], sy[i + n], sz[i + n]));
        }
        if (n > 1) grouped += n;
        covered += n;
        i += n;
    }
    EXPECT_EQ(covered, sx.size());
    EXPECT_GT(grouped, sx.size() / 2);  // about 2.5 particles per cell here
    // A bound on the group is respected.
    EXPECT_LE(same_cell_count(g, sx.data(), sy.data(), sz.data(), 0, 2), 2u);
}

// The column passes' schedule (sph/simd/particle_blocks.hpp): each x-column holding particles
// is visited once, and the columns that write into the same particles (closer than the number
// of phases) do so in phase order, the same order on any number of threads. Each visit here
// writes as the passes do: into its own column and the next (2 phases: the fluid pairs) or
// into the columns beside it (3 phases: the walls), and takes a moment, so that threads overlap.
// The cell ranges of a set with `per_cell` particles in every cell but those of the x-column
// `empty`.
CellRanges ranges_with_empty_column(const GridGeometry& g, uint32_t per_cell, long empty) {
    const long per_column = long(g.ny) * long(g.nz);
    CellRanges cells;
    cells.start.assign(g.cell_count() + 1, 0);
    uint32_t total = 0;
    for (long c = 0; c < long(g.nx); ++c)
        for (long k = 0; k < per_column; ++k) {
            cells.start[size_t(c * per_column + k)] = total;
            total += c == empty ? 0 : per_cell;
        }
    cells.start.back() = total;
    return cells;
}

TEST(ColumnPhases, ColumnsThatShareParticlesRunInPhaseOrderOnAnyThreadCount) {
    const GridGeometry g = GridGeometry::covering({0, 0, 0}, {1.3f, 0.2f, 0.2f}, 0.1f, 1);
    ASSERT_EQ(g.nx, 13);
    const long nx = g.nx;
    const CellRanges cells = ranges_with_empty_column(g, 3, 6);
    const int threads_before = omp_get_max_threads();
    for (const int phases : {2, 3}) {
        std::vector<std::vector<long>> reference;
        for (const int threads : {1, 2, 4}) {
            omp_set_num_threads(threads);
            std::vector<std::vector<long>> writers(
                static_cast<size_t>(nx));  // who wrote into each column
            std::vector<int> visits(size_t(nx), 0);
            for_each_column_of_passes(
                g, column_pass(cells, phases, [&](size_t begin, size_t end, long c) {
                    EXPECT_EQ(begin, size_t(column_start(g, cells, c)));
                    EXPECT_EQ(end, size_t(column_start(g, cells, c + 1)));
                    ++visits[size_t(c)];
                    for (long t = std::max(0L, c - (phases - 2)); t <= std::min(nx - 1, c + 1);
                         ++t) {
                        writers[size_t(t)].push_back(c);
                        std::this_thread::sleep_for(std::chrono::microseconds(200));
                    }
                }));
            for (long c = 0; c < nx; ++c) {
                EXPECT_EQ(visits[size_t(c)], c == 6 ? 0 : 1) << "column " << c;
                const std::vector<long>& w = writers[size_t(c)];
                for (size_t k = 1; k < w.size(); ++k)
                    EXPECT_LT(w[k - 1] % phases, w[k] % phases)
                        << phases << " phases, " << threads << " threads: column " << c
                        << " written by " << w[k - 1] << " then " << w[k];
            }
            if (threads == 1)
                reference = writers;
            else
                EXPECT_EQ(writers, reference) << phases << " phases, " << threads << " threads";
        }
    }
    omp_set_num_threads(threads_before);
}

// Passes in one schedule (for_each_column_of_passes): the fluid pairs' pass (2 phases, into
// its own sums) runs beside the walls' (3 phases, into theirs), and the bodies' pass follows
// the walls' (into the same sums): every column of each pass once, and within the walls'
// sums each column written by the walls' columns in phase order, then by the bodies' in phase
// order, the same on 1, 2 and 4 threads.
TEST(ColumnPhases, AFollowingPassWritesAfterThePassBeforeItOnAnyThreadCount) {
    const GridGeometry g = GridGeometry::covering({0, 0, 0}, {1.3f, 0.2f, 0.2f}, 0.1f, 1);
    ASSERT_EQ(g.nx, 13);
    const long nx = g.nx;
    const CellRanges fluid = ranges_with_empty_column(g, 2, 6),
                     walls = ranges_with_empty_column(g, 2, -1),
                     bodies = ranges_with_empty_column(g, 2, 3);
    const int threads_before = omp_get_max_threads();
    using Writes = std::vector<std::vector<std::pair<int, long>>>;  // (pass, column) per column
    Writes fluid_reference, boundary_reference;
    for (const int threads : {1, 2, 4}) {
        omp_set_num_threads(threads);
        Writes fluid_sums(static_cast<size_t>(nx)), boundary_sums(static_cast<size_t>(nx));
        std::vector<int> visits(size_t(3 * nx), 0);
        auto writer = [&](int pass, Writes& sums, long from, long to) {
            return [&, pass, from, to](size_t, size_t, long c) {
                ++visits[size_t(pass * nx + c)];
                for (long t = std::max(0L, c + from); t <= std::min(nx - 1, c + to); ++t) {
                    sums[size_t(t)].emplace_back(pass, c);
                    std::this_thread::sleep_for(std::chrono::microseconds(200));
                }
            };
        };
        for_each_column_of_passes(g, column_pass(fluid, 2, writer(0, fluid_sums, 0, 1)),
                                  column_pass(walls, 3, writer(1, boundary_sums, -1, 1)),
                                  column_pass(bodies, 3, writer(2, boundary_sums, -1, 1), true));
        for (long c = 0; c < nx; ++c) {
            EXPECT_EQ(visits[size_t(c)], c == 6 ? 0 : 1) << "fluid column " << c;
            EXPECT_EQ(visits[size_t(nx + c)], 1) << "wall column " << c;
            EXPECT_EQ(visits[size_t(2 * nx + c)], c == 3 ? 0 : 1) << "body column " << c;
            const auto& f = fluid_sums[size_t(c)];
            for (size_t k = 1; k < f.size(); ++k)
                EXPECT_LT(f[k - 1].second % 2, f[k].second % 2) << threads << " threads";
            const auto& w = boundary_sums[size_t(c)];
            for (size_t k = 1; k < w.size(); ++k) {
                const auto [pass0, c0] = w[k - 1];
                const auto [pass1, c1] = w[k];
                EXPECT_TRUE(pass0 < pass1 || (pass0 == pass1 && c0 % 3 < c1 % 3))
                    << threads << " threads: column " << c << " written by pass " << pass0
                    << " column " << c0 << ", then by pass " << pass1 << " column " << c1;
            }
        }
        if (threads == 1) {
            fluid_reference = fluid_sums, boundary_reference = boundary_sums;
        } else {
            EXPECT_EQ(fluid_sums, fluid_reference) << threads << " threads";
            EXPECT_EQ(boundary_sums, boundary_reference) << threads << " threads";
        }
    }
    omp_set_num_threads(threads_before);
}

// add_to_lanes (sph/simd/simd_kernels-inl.h) loads and stores whole vectors within a
// column's owned range (owned_columns: c ... c + 1 for the fluid pairs' pass, c - 1 ... c + 1
// for the walls' and the bodies' passes), so no two columns that run at the same time may own
// overlapping ranges of the same sums: checked on 2 and 4 threads while every column holds
// its range for a moment. The fluid pairs' sums and the boundary's are different arrays.
TEST(ColumnPhases, ColumnsRunningTogetherOwnDisjointRanges) {
    const GridGeometry g = GridGeometry::covering({0, 0, 0}, {1.3f, 0.2f, 0.2f}, 0.1f, 1);
    ASSERT_EQ(g.nx, 13);
    const CellRanges fluid = ranges_with_empty_column(g, 2, 6),
                     walls = ranges_with_empty_column(g, 2, -1),
                     bodies = ranges_with_empty_column(g, 2, 3);
    const OwnedRange none = owned_columns(g, fluid, 6, 7);  // the empty column
    EXPECT_EQ(none.lo, none.hi);
    EXPECT_FALSE(none.holds(none.lo, 1));
    const OwnedRange all = owned_columns(g, fluid, -1, 20);  // clamped to the grid
    EXPECT_EQ(all.lo, 0u);
    EXPECT_EQ(all.hi, size_t(column_start(g, fluid, g.nx)));
    EXPECT_TRUE(all.holds(0, all.hi));
    EXPECT_FALSE(all.holds(1, all.hi));
    const int threads_before = omp_get_max_threads();
    for (const int threads : {2, 4}) {
        omp_set_num_threads(threads);
        std::mutex mutex;
        std::vector<OwnedRange> active[2];  // per group of sums: the fluid's, the boundary's
        size_t overlaps = 0, most_at_once = 0;
        auto owner = [&](int sums, long from, long to) {
            return [&, sums, from, to](size_t, size_t, long c) {
                const OwnedRange mine = owned_columns(g, fluid, c + from, c + to + 1);
                {
                    const std::lock_guard<std::mutex> lock(mutex);
                    for (const OwnedRange& other : active[sums])  // empty ones own nothing
                        overlaps += mine.lo < mine.hi && mine.lo < other.hi && other.lo < mine.hi;
                    active[sums].push_back(mine);
                    most_at_once = std::max(most_at_once, active[0].size() + active[1].size());
                }
                std::this_thread::sleep_for(std::chrono::microseconds(500));
                const std::lock_guard<std::mutex> lock(mutex);
                auto& list = active[sums];
                for (size_t k = 0; k < list.size(); ++k)
                    if (list[k].lo == mine.lo && list[k].hi == mine.hi) {
                        list.erase(list.begin() + long(k));
                        break;
                    }
            };
        };
        for_each_column_of_passes(g, column_pass(fluid, 2, owner(0, 0, 1)),
                                  column_pass(walls, 3, owner(1, -1, 1)),
                                  column_pass(bodies, 3, owner(1, -1, 1), true));
        EXPECT_EQ(overlaps, 0u) << threads << " threads";
        EXPECT_GE(most_at_once, 2u) << threads << " threads: columns never ran together";
    }
    omp_set_num_threads(threads_before);
}

}  // namespace
}  // namespace buoy
